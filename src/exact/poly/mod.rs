//! Sparse multivariate polynomials over ℚ with packed monomials.
//!
//! A monomial is an exponent vector packed eight variables to a `u64` word, one byte per
//! variable with the top bit of each byte kept clear as an overflow guard, so exponents go up to
//! 127 and the product of two monomials is a word-wise integer addition. Variable `v` lives in
//! word `v / 8`, byte `7 - v % 8`, so comparing the words as integers, first word first, is the
//! lexicographic order with variable 0 the most significant.
//!
//! **Invariant (canonical form):** terms are sorted strictly descending, no coefficient is zero,
//! and the number of words per monomial is the least that holds every exponent (zero for a
//! constant polynomial). Equal polynomials therefore have identical representations and
//! `Eq`/`Hash` are structural.

mod gcd;
mod mul;

use super::coeff::Q;
use crate::budget::{self, Exceeded};
pub use gcd::gcd_with;
use mul::{mul_by_term, mul_compressed, mul_generic, mul_keyed};
use std::cmp::Ordering;
use std::collections::HashMap;
use std::hash::Hasher;
use std::sync::Arc;

/// A variable (generator) index.
pub type Var = u32;

/// A monomial as the list of its variables with their exponents.
pub type VarPowers = Vec<(Var, u32)>;

/// The largest exponent a variable may reach in one monomial.
pub const MAX_EXPONENT: u32 = 127;
/// The largest number of terms a polynomial may have.
pub const MAX_TERMS: usize = 4_000_000;

const GUARD: u64 = 0x8080_8080_8080_8080;

/// A polynomial operation that would exceed a limit.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PolyError {
    /// An exponent above [`MAX_EXPONENT`].
    DegreeLimit,
    /// More than [`MAX_TERMS`] terms.
    TermLimit,
    /// The memory or time limit of the statement ([`crate::budget`]).
    Budget(Exceeded),
    /// A polynomial gcd without a caller's work account did more than this many term
    /// operations ([`GCD_WORK_LIMIT`]).
    WorkLimit(u64),
    /// An internal inconsistency (a checked exact division that failed).
    Internal(&'static str),
}

impl From<Exceeded> for PolyError {
    fn from(e: Exceeded) -> Self {
        PolyError::Budget(e)
    }
}

impl std::fmt::Display for PolyError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PolyError::DegreeLimit => write!(f, "a degree exceeds the limit of {MAX_EXPONENT}"),
            PolyError::TermLimit => {
                write!(f, "a polynomial exceeds the limit of {MAX_TERMS} terms")
            }
            PolyError::Budget(e) => write!(f, "{e}"),
            PolyError::WorkLimit(n) => {
                write!(
                    f,
                    "a polynomial gcd exceeds its limit of {n} term operations"
                )
            }
            PolyError::Internal(m) => write!(f, "internal: {m}"),
        }
    }
}

/// A polynomial with rational coefficients in canonical form.
#[derive(Clone, PartialEq, Eq, Hash)]
pub struct Poly {
    nw: usize,
    // Shared storage: a clone is two reference-count increments, and `neg`/`scale` keep the
    // exponents of their operand. Mutation goes through `Arc::make_mut` (copy on write).
    exps: Arc<Store<u64>>,
    coeffs: Arc<Store<Q>>,
}

/// The storage of a polynomial's exponents or coefficients, counted against the memory budget
/// of the thread ([`crate::budget`]) for as long as it lives. Its length and capacity never
/// change (it is only mutated through slices), so what is counted when it is made is what is
/// given back when it is dropped.
#[derive(Default)]
struct Store<T: Weigh> {
    v: Vec<T>,
    counted: usize,
}

/// The heap bytes a value holds besides its own size.
trait Weigh: Sized {
    fn heap_bytes(&self) -> usize {
        0
    }
}

impl Weigh for u64 {}

impl Weigh for Q {
    fn heap_bytes(&self) -> usize {
        match self {
            Q::Small(..) => 0,
            Q::Big(r) => {
                std::mem::size_of::<num_rational::BigRational>()
                    + ((r.numer().bits() + r.denom().bits()) / 8) as usize
                    + 16
            }
        }
    }
}

/// The bytes polynomial storage of `n` elements of type `T` takes, at least.
fn store_bytes<T>(n: usize) -> usize {
    n.saturating_mul(std::mem::size_of::<T>())
}

impl<T: Weigh> Store<T> {
    fn new(v: Vec<T>) -> Store<T> {
        let mut counted = store_bytes::<T>(v.capacity());
        if std::mem::needs_drop::<T>() {
            counted = v
                .iter()
                .fold(counted, |acc, x| acc.saturating_add(x.heap_bytes()));
        }
        crate::budget::note_poly(counted as isize);
        Store { v, counted }
    }
}

/// The bytes `n` terms with `nw` words per monomial take, at least.
fn term_bytes(n: usize, nw: usize) -> usize {
    n.saturating_mul(nw * 8 + std::mem::size_of::<Q>())
}

fn store<T: Weigh>(v: Vec<T>) -> Arc<Store<T>> {
    Arc::new(Store::new(v))
}

// The storage of the commonest polynomials, shared by all of them on a thread: the empty
// exponents (every constant), the empty coefficients (zero) and the coefficient list `[1]`
// (one). A constant then takes one allocation (its coefficients), and zero and one none.
// They are never mutated in place: `Arc::make_mut` copies a shared store first.
thread_local! {
    static NO_EXPS: Arc<Store<u64>> = uncounted(Vec::new());
    static NO_COEFFS: Arc<Store<Q>> = uncounted(Vec::new());
    static ONE_COEFFS: Arc<Store<Q>> = uncounted(vec![Q::ONE]);
}

/// A shared store, counted against no statement (it outlives them all).
fn uncounted<T: Weigh>(v: Vec<T>) -> Arc<Store<T>> {
    Arc::new(Store { v, counted: 0 })
}

fn shared<T: Weigh>(
    key: &'static std::thread::LocalKey<Arc<Store<T>>>,
    make: fn() -> Vec<T>,
) -> Arc<Store<T>> {
    // After the thread's locals are gone (a value dropped late in the thread's exit), a store
    // of its own does the same.
    key.try_with(Arc::clone).unwrap_or_else(|_| store(make()))
}

fn no_exps() -> Arc<Store<u64>> {
    shared(&NO_EXPS, Vec::new)
}

fn no_coeffs() -> Arc<Store<Q>> {
    shared(&NO_COEFFS, Vec::new)
}

fn one_coeffs() -> Arc<Store<Q>> {
    shared(&ONE_COEFFS, || vec![Q::ONE])
}

/// The exponent storage of `exps`: the shared empty one when there are none.
fn exps_store(exps: Vec<u64>) -> Arc<Store<u64>> {
    if exps.is_empty() {
        no_exps()
    } else {
        store(exps)
    }
}

impl Default for Poly {
    fn default() -> Poly {
        Poly {
            nw: 0,
            exps: no_exps(),
            coeffs: no_coeffs(),
        }
    }
}

impl<T: Weigh> Drop for Store<T> {
    fn drop(&mut self) {
        if self.counted != 0 {
            crate::budget::note_poly(-(self.counted as isize));
        }
    }
}

impl<T: Weigh + Clone> Clone for Store<T> {
    fn clone(&self) -> Self {
        Store::new(self.v.clone())
    }
}

impl<T: Weigh + PartialEq> PartialEq for Store<T> {
    fn eq(&self, o: &Self) -> bool {
        self.v == o.v
    }
}

impl<T: Weigh + Eq> Eq for Store<T> {}

impl<T: Weigh + std::hash::Hash> std::hash::Hash for Store<T> {
    fn hash<H: Hasher>(&self, h: &mut H) {
        self.v.hash(h);
    }
}

impl<T: Weigh> std::ops::Deref for Store<T> {
    type Target = [T];
    fn deref(&self) -> &[T] {
        &self.v
    }
}

impl<T: Weigh> std::ops::DerefMut for Store<T> {
    fn deref_mut(&mut self) -> &mut [T] {
        &mut self.v
    }
}

/// A borrowed term of a polynomial.
#[derive(Clone, Copy, Debug)]
pub struct Term<'a> {
    words: &'a [u64],
    /// The coefficient.
    pub coeff: &'a Q,
}

fn word_of(v: Var) -> usize {
    (v / 8) as usize
}

fn shift_of(v: Var) -> u32 {
    8 * (7 - v % 8)
}

impl<'a> Term<'a> {
    /// The exponent of variable `v`.
    pub fn exp(&self, v: Var) -> u32 {
        self.words
            .get(word_of(v))
            .map_or(0, |w| ((w >> shift_of(v)) & 0x7f) as u32)
    }

    /// The packed exponent words.
    pub(crate) fn words(&self) -> &'a [u64] {
        self.words
    }

    /// The variables with nonzero exponents, with their exponents, in increasing order.
    pub fn vars(&self) -> Vec<(Var, u32)> {
        let mut out = Vec::new();
        for (wi, w) in self.words.iter().enumerate() {
            if *w == 0 {
                continue;
            }
            for b in 0..8u32 {
                let e = ((w >> (8 * (7 - b))) & 0x7f) as u32;
                if e != 0 {
                    out.push((wi as Var * 8 + b, e));
                }
            }
        }
        out
    }

    /// Whether the monomial is 1.
    pub fn is_constant(&self) -> bool {
        self.words.iter().all(|w| *w == 0)
    }
}

/// Packs an exponent list into words.
fn pack(vars: &[(Var, u32)]) -> Result<Vec<u64>, PolyError> {
    let nw = vars
        .iter()
        .filter(|(_, e)| *e > 0)
        .map(|(v, _)| word_of(*v) + 1)
        .max()
        .unwrap_or(0);
    let mut words = vec![0u64; nw];
    for &(v, e) in vars {
        if e == 0 {
            continue;
        }
        let w = &mut words[word_of(v)];
        let cur = ((*w >> shift_of(v)) & 0x7f) as u32;
        let total = cur + e;
        if total > MAX_EXPONENT {
            return Err(PolyError::DegreeLimit);
        }
        *w = (*w & !(0x7f << shift_of(v))) | ((total as u64) << shift_of(v));
    }
    Ok(words)
}

fn cmp_words(a: &[u64], b: &[u64]) -> Ordering {
    // Both slices have the same length inside one operation; a shorter one is padded with zeros.
    let n = a.len().max(b.len());
    for i in 0..n {
        let x = a.get(i).copied().unwrap_or(0);
        let y = b.get(i).copied().unwrap_or(0);
        match x.cmp(&y) {
            Ordering::Equal => {}
            o => return o,
        }
    }
    Ordering::Equal
}

impl Poly {
    fn raw(nw: usize, exps: Vec<u64>, coeffs: Vec<Q>) -> Poly {
        Poly {
            nw,
            exps: exps_store(exps),
            coeffs: store(coeffs),
        }
    }

    /// The zero polynomial.
    pub fn zero() -> Poly {
        Poly::default()
    }

    /// The constant `c`.
    pub fn constant(c: Q) -> Poly {
        if c.is_zero() {
            return Poly::zero();
        }
        let coeffs = if c == Q::ONE {
            one_coeffs()
        } else {
            store(vec![c])
        };
        Poly {
            nw: 0,
            exps: no_exps(),
            coeffs,
        }
    }

    /// The constant one.
    pub fn one() -> Poly {
        Poly::constant(Q::ONE)
    }

    /// The integer `n`.
    pub fn int(n: i64) -> Poly {
        Poly::constant(Q::int(n))
    }

    /// The variable `v`.
    pub fn var(v: Var) -> Poly {
        Poly::monomial(Q::ONE, &[(v, 1)]).unwrap_or_default()
    }

    /// `c · Π v^e`.
    pub fn monomial(c: Q, vars: &[(Var, u32)]) -> Result<Poly, PolyError> {
        if c.is_zero() {
            return Ok(Poly::zero());
        }
        let words = pack(vars)?;
        Ok(Poly::raw(words.len(), words, vec![c]))
    }

    /// Builds a polynomial from arbitrary terms (unsorted, possibly repeated or zero).
    pub fn from_terms(terms: Vec<(Vec<(Var, u32)>, Q)>) -> Result<Poly, PolyError> {
        let mut acc = Poly::zero();
        for (m, c) in terms {
            acc = acc.add(&Poly::monomial(c, &m)?);
        }
        Ok(acc)
    }

    /// Builds from packed words (each of length `nw`) and coefficients, sorting and
    /// combining as needed.
    fn from_raw(nw: usize, mut items: Vec<(Vec<u64>, Q)>) -> Poly {
        items.sort_by(|a, b| cmp_words(&b.0, &a.0));
        let mut exps = Vec::with_capacity(items.len() * nw);
        let mut coeffs: Vec<Q> = Vec::with_capacity(items.len());
        let mut last: Option<Vec<u64>> = None;
        for (w, c) in items {
            if last.as_ref() == Some(&w) {
                if let Some(lc) = coeffs.last_mut() {
                    *lc = lc.add(&c);
                }
                continue;
            }
            if let Some(lc) = coeffs.last() {
                if lc.is_zero() {
                    coeffs.pop();
                    exps.truncate(exps.len() - nw);
                }
            }
            exps.extend_from_slice(&w);
            coeffs.push(c);
            last = Some(w);
        }
        if let Some(lc) = coeffs.last() {
            if lc.is_zero() {
                coeffs.pop();
                exps.truncate(exps.len() - nw);
            }
        }
        let mut p = Poly::raw(nw, exps, coeffs);
        p.trim();
        p
    }

    /// Restores the least word count after an operation.
    fn trim(&mut self) {
        while self.nw > 0 {
            let last = self.nw - 1;
            let any = (0..self.coeffs.len()).any(|i| self.exps[i * self.nw + last] != 0);
            if any {
                break;
            }
            let nw = self.nw;
            let mut out = Vec::with_capacity(self.coeffs.len() * (nw - 1));
            for i in 0..self.coeffs.len() {
                out.extend_from_slice(&self.exps[i * nw..i * nw + nw - 1]);
            }
            self.exps = exps_store(out);
            self.nw -= 1;
        }
        if self.coeffs.is_empty() {
            self.nw = 0;
            self.exps = no_exps();
        }
    }

    /// The bytes the terms take, at least (not counting big coefficients).
    pub(crate) fn approx_bytes(&self) -> usize {
        term_bytes(self.len(), self.nw)
    }

    /// The number of terms.
    pub fn len(&self) -> usize {
        self.coeffs.len()
    }

    /// Whether there are no terms (the zero polynomial).
    pub fn is_empty(&self) -> bool {
        self.coeffs.is_empty()
    }

    /// Whether this is the zero polynomial.
    pub fn is_zero(&self) -> bool {
        self.coeffs.is_empty()
    }

    /// The constant value when the polynomial is constant.
    pub fn as_constant(&self) -> Option<Q> {
        match self.coeffs.len() {
            0 => Some(Q::ZERO),
            1 if self.nw == 0 => Some(self.coeffs[0].clone()),
            _ => None,
        }
    }

    /// The `i`-th term (in descending order).
    pub fn term(&self, i: usize) -> Option<Term<'_>> {
        let c = self.coeffs.get(i)?;
        Some(Term {
            words: &self.exps[i * self.nw..(i + 1) * self.nw],
            coeff: c,
        })
    }

    /// The terms in descending order.
    pub fn terms(&self) -> impl Iterator<Item = Term<'_>> + '_ {
        (0..self.coeffs.len()).filter_map(move |i| self.term(i))
    }

    /// The leading (greatest) term.
    pub fn leading(&self) -> Option<Term<'_>> {
        self.term(0)
    }

    /// The highest-indexed variable that occurs.
    pub fn max_var(&self) -> Option<Var> {
        self.vars().last().copied()
    }

    /// Whether variable `v` occurs.
    pub fn contains(&self, v: Var) -> bool {
        self.terms().any(|t| t.exp(v) > 0)
    }

    /// The set of variables that occur, ascending.
    pub fn vars(&self) -> Vec<Var> {
        let mut out = Vec::new();
        self.any_var(|v| {
            out.push(v);
            false
        });
        out
    }

    /// Whether `f` holds for some variable that occurs, asked in increasing order up to the
    /// first that it holds for; without allocating.
    pub fn any_var(&self, mut f: impl FnMut(Var) -> bool) -> bool {
        let nw = self.nw;
        for wi in 0..nw {
            let mask = self.exps.chunks_exact(nw).fold(0u64, |m, t| m | t[wi]);
            for b in 0..8u32 {
                if (mask >> (8 * (7 - b))) & 0x7f != 0 && f(wi as Var * 8 + b) {
                    return true;
                }
            }
        }
        false
    }

    /// The degree in variable `v`.
    pub fn degree(&self, v: Var) -> u32 {
        self.terms().map(|t| t.exp(v)).max().unwrap_or(0)
    }

    /// The total degree.
    pub fn total_degree(&self) -> u32 {
        self.terms()
            .map(|t| t.vars().iter().map(|(_, e)| e).sum())
            .max()
            .unwrap_or(0)
    }

    /// The sum.
    pub fn add(&self, o: &Poly) -> Poly {
        self.merge(o, false)
    }

    /// The difference.
    pub fn sub(&self, o: &Poly) -> Poly {
        self.merge(o, true)
    }

    /// The sum, within the memory and time limits of the statement ([`crate::budget`]).
    pub fn try_add(&self, o: &Poly) -> Result<Poly, PolyError> {
        Poly::merge_fits(self, o)?;
        Ok(self.merge(o, false))
    }

    /// The difference, within the memory and time limits of the statement.
    pub fn try_sub(&self, o: &Poly) -> Result<Poly, PolyError> {
        Poly::merge_fits(self, o)?;
        Ok(self.merge(o, true))
    }

    /// Whether a sum of `a` and `b` fits the budget.
    fn merge_fits(a: &Poly, b: &Poly) -> Result<(), PolyError> {
        let nw = a.nw.max(b.nw);
        let n = a.len().saturating_add(b.len());
        budget::reserve(term_bytes(n, nw))?;
        if n > 256 {
            budget::check_time()?;
        } else {
            budget::tick()?;
        }
        Ok(())
    }

    fn merge(&self, o: &Poly, negate: bool) -> Poly {
        if o.is_zero() {
            return self.clone();
        }
        if self.is_zero() {
            return if negate { o.neg() } else { o.clone() };
        }
        // Monomials of fewer words are padded with zero words as they are copied.
        let (wa, wb) = (self.nw, o.nw);
        let nw = wa.max(wb);
        let (na, nb) = (self.len(), o.len());
        let mut exps = Vec::with_capacity((na + nb) * nw);
        let mut coeffs = Vec::with_capacity(na + nb);
        let push = |exps: &mut Vec<u64>, m: &[u64]| {
            exps.extend_from_slice(m);
            exps.extend(std::iter::repeat_n(0u64, nw - m.len()));
        };
        let (mut i, mut j) = (0, 0);
        while i < na && j < nb {
            let a = &self.exps[i * wa..(i + 1) * wa];
            let b = &o.exps[j * wb..(j + 1) * wb];
            match cmp_words(a, b) {
                Ordering::Greater => {
                    push(&mut exps, a);
                    coeffs.push(self.coeffs[i].clone());
                    i += 1;
                }
                Ordering::Less => {
                    push(&mut exps, b);
                    let c = &o.coeffs[j];
                    coeffs.push(if negate { c.neg() } else { c.clone() });
                    j += 1;
                }
                Ordering::Equal => {
                    let c = if negate {
                        self.coeffs[i].sub(&o.coeffs[j])
                    } else {
                        self.coeffs[i].add(&o.coeffs[j])
                    };
                    if !c.is_zero() {
                        push(&mut exps, a);
                        coeffs.push(c);
                    }
                    i += 1;
                    j += 1;
                }
            }
        }
        for k in i..na {
            push(&mut exps, &self.exps[k * wa..(k + 1) * wa]);
        }
        coeffs.extend_from_slice(&self.coeffs[i..]);
        for k in j..nb {
            push(&mut exps, &o.exps[k * wb..(k + 1) * wb]);
        }
        if negate {
            coeffs.extend(o.coeffs[j..].iter().map(Q::neg));
        } else {
            coeffs.extend_from_slice(&o.coeffs[j..]);
        }
        let mut p = Poly::raw(nw, exps, coeffs);
        p.trim();
        p
    }

    /// The negation.
    pub fn neg(&self) -> Poly {
        Poly {
            nw: self.nw,
            exps: self.exps.clone(),
            coeffs: store(self.coeffs.iter().map(Q::neg).collect()),
        }
    }

    /// The product with a constant.
    pub fn scale(&self, c: &Q) -> Poly {
        if c.is_zero() {
            return Poly::zero();
        }
        if c.is_one() {
            return self.clone();
        }
        Poly {
            nw: self.nw,
            exps: self.exps.clone(),
            coeffs: store(self.coeffs.iter().map(|x| x.mul(c)).collect()),
        }
    }

    /// The product.
    pub fn mul(&self, o: &Poly) -> Result<Poly, PolyError> {
        budget::tick()?;
        if self.is_zero() || o.is_zero() {
            return Ok(Poly::zero());
        }
        if let Some(c) = self.as_constant() {
            return Ok(o.scale(&c));
        }
        if let Some(c) = o.as_constant() {
            return Ok(self.scale(&c));
        }
        budget::check_time()?;
        let nw = self.nw.max(o.nw);
        // Multiply the longer polynomial by each term of the shorter one.
        let (a, b) = if self.len() <= o.len() {
            (self, o)
        } else {
            (o, self)
        };
        if a.len() == 1 {
            return mul_by_term(b, a, nw);
        }
        // The operands' keys and the heap of rows; the product's own storage is checked as it
        // grows (see `grow_fits`).
        budget::reserve(
            (a.len() + b.len())
                .saturating_mul(16)
                .saturating_add(a.len().min(1 << 16).saturating_mul(32)),
        )?;
        if let Some(r) = mul_compressed(a, b, nw) {
            return r;
        }
        match nw {
            1 => mul_keyed::<[u64; 1]>(a, b, nw),
            2 => mul_keyed::<[u64; 2]>(a, b, nw),
            3 | 4 => mul_keyed::<[u64; 4]>(a, b, nw),
            5..=8 => mul_keyed::<[u64; 8]>(a, b, nw),
            9..=16 => mul_keyed::<[u64; 16]>(a, b, nw),
            _ => mul_generic(a, b, nw),
        }
    }

    /// The product of owned operands: when one is a single term the other's storage is
    /// reused (the terms keep their order), otherwise as [`Poly::mul`].
    pub(crate) fn mul_owned(self, o: Poly) -> Result<Poly, PolyError> {
        budget::tick()?;
        if self.is_zero() || o.is_zero() {
            return Ok(Poly::zero());
        }
        if o.len() == 1 && self.nw >= o.nw {
            let mut p = self;
            p.mul_term_in_place(&o)?;
            return Ok(p);
        }
        if self.len() == 1 && o.nw >= self.nw {
            let mut p = o;
            p.mul_term_in_place(&self)?;
            return Ok(p);
        }
        self.mul(&o)
    }

    /// Multiplies in place by the one-term `t`, which has no more words than `self`.
    fn mul_term_in_place(&mut self, t: &Poly) -> Result<(), PolyError> {
        let nw = self.nw;
        // Shared storage is copied before it is changed.
        budget::reserve(term_bytes(self.len(), nw))?;
        if t.nw > 0 {
            let tw = &t.exps[..t.nw];
            let mut bad = 0u64;
            for chunk in Arc::make_mut(&mut self.exps).chunks_exact_mut(nw) {
                for (w, x) in chunk.iter_mut().zip(tw) {
                    *w = w.wrapping_add(*x);
                    bad |= *w;
                }
            }
            if bad & GUARD != 0 {
                return Err(PolyError::DegreeLimit);
            }
        }
        let c = &t.coeffs[0];
        if !c.is_one() {
            for x in Arc::make_mut(&mut self.coeffs).iter_mut() {
                *x = x.mul(c);
            }
        }
        Ok(())
    }

    /// The negation, in place.
    pub(crate) fn negated(mut self) -> Poly {
        for c in Arc::make_mut(&mut self.coeffs).iter_mut() {
            *c = c.neg();
        }
        self
    }

    /// `self^e`.
    pub fn pow(&self, e: u32) -> Result<Poly, PolyError> {
        let mut acc = Poly::one();
        let mut base = self.clone();
        let mut e = e;
        while e > 0 {
            if e & 1 == 1 {
                acc = acc.mul(&base)?;
            }
            e >>= 1;
            if e > 0 {
                base = base.mul(&base)?;
            }
        }
        Ok(acc)
    }

    /// Writes `self = Σ_k v^k · c_k` and returns the `c_k` (free of `v`), index `k`.
    pub fn split_var(&self, v: Var) -> Vec<Poly> {
        let deg = self.degree(v) as usize;
        let mut parts: Vec<(Vec<u64>, Vec<Q>)> = vec![(Vec::new(), Vec::new()); deg + 1];
        let wi = word_of(v);
        let sh = shift_of(v);
        for t in self.terms() {
            let e = t.exp(v) as usize;
            let (exps, coeffs) = &mut parts[e];
            let start = exps.len();
            exps.extend_from_slice(t.words);
            if let Some(x) = exps.get_mut(start + wi) {
                *x &= !(0x7f << sh);
            }
            coeffs.push(t.coeff.clone());
        }
        parts
            .into_iter()
            .map(|(exps, coeffs)| {
                // Removing one variable keeps the relative order of the terms.
                let mut p = Poly::raw(self.nw, exps, coeffs);
                p.trim();
                p
            })
            .collect()
    }

    /// Multiplies by the monomial `Π v^e`.
    pub fn mul_monomial(&self, vars: &[(Var, u32)]) -> Result<Poly, PolyError> {
        self.mul(&Poly::monomial(Q::ONE, vars)?)
    }

    /// Substitutes for every variable: each `v` for which `img(v)` is `Some` is replaced by
    /// that polynomial; the others stay. Powers of images are cached per variable.
    pub fn substitute(&self, img: &dyn Fn(Var) -> Option<Poly>) -> Result<Poly, PolyError> {
        let vars = self.vars();
        let mut images: HashMap<Var, Poly> = HashMap::new();
        for v in &vars {
            if let Some(p) = img(*v) {
                images.insert(*v, p);
            }
        }
        if images.is_empty() {
            return Ok(self.clone());
        }
        // The images that are numbers (a rational point) multiply each term's coefficient in
        // ℚ; only the others are multiplied as polynomials.
        let numbers: HashMap<Var, Q> = images
            .iter()
            .filter_map(|(v, p)| p.as_constant().map(|c| (*v, c)))
            .collect();
        let mut number_powers: HashMap<(Var, u32), Q> = HashMap::new();
        let mut number_power = |v: Var, e: u32, c: &Q| -> Q {
            number_powers
                .entry((v, e))
                .or_insert_with(|| c.pow(e))
                .clone()
        };
        if numbers.len() == vars.len() {
            // Every variable is replaced by a number: the value, summed in ℚ.
            let mut value = Q::int(0);
            for t in self.terms() {
                let mut c = t.coeff.clone();
                for (v, e) in t.vars() {
                    if let Some(x) = numbers.get(&v) {
                        c = c.mul(&number_power(v, e, x));
                    }
                }
                value = value.add(&c);
            }
            return Ok(Poly::constant(value));
        }
        let mut cache: HashMap<(Var, u32), Poly> = HashMap::new();
        let mut acc = Poly::zero();
        for t in self.terms() {
            let mut keep = Vec::new();
            let mut c = t.coeff.clone();
            let mut factor: Option<Poly> = None;
            for (v, e) in t.vars() {
                if let Some(x) = numbers.get(&v) {
                    c = c.mul(&number_power(v, e, x));
                } else if let Some(p) = images.get(&v) {
                    let pe = match cache.get(&(v, e)) {
                        Some(x) => x.clone(),
                        None => {
                            let x = p.pow(e)?;
                            cache.insert((v, e), x.clone());
                            x
                        }
                    };
                    factor = Some(match factor {
                        Some(f) => f.mul(&pe)?,
                        None => pe,
                    });
                } else {
                    keep.push((v, e));
                }
            }
            if c.is_zero() {
                continue;
            }
            let factor = match factor {
                Some(f) => f.scale(&c),
                None => Poly::constant(c),
            };
            acc = acc.try_add(&factor.mul_monomial(&keep)?)?;
            if acc.len() > MAX_TERMS {
                return Err(PolyError::TermLimit);
            }
        }
        Ok(acc)
    }

    /// Exact division: `Some(q)` with `self = q · d` when `d` divides `self` in ℚ\[vars\].
    /// A limit reads as `None` here; a caller whose decision rests on the answer must use
    /// [`Poly::try_div_exact`].
    pub fn div_exact(&self, d: &Poly) -> Option<Poly> {
        self.try_div_exact(d).ok().flatten()
    }

    /// Exact division: `Ok(Some(q))` with `self = q · d` when `d` divides `self` in ℚ\[vars\],
    /// `Ok(None)` when it does not, and an error when a limit stopped the division (which then
    /// says nothing about divisibility).
    pub fn try_div_exact(&self, d: &Poly) -> Result<Option<Poly>, PolyError> {
        if d.is_zero() {
            return Ok(None);
        }
        if let Some(c) = d.as_constant() {
            return Ok(c.inv().map(|i| self.scale(&i)));
        }
        let Some(lead) = d.leading() else {
            return Ok(None);
        };
        let lead_vars = lead.vars();
        // Degrees add in a product, in each variable and in total: a quotient term outside
        // these bounds proves that `d` does not divide.
        let mut max_exp: Vec<(Var, u32)> = Vec::new();
        for v in self.vars().into_iter().chain(d.vars()) {
            if max_exp.iter().any(|(w, _)| *w == v) {
                continue;
            }
            let Some(e) = self.degree(v).checked_sub(d.degree(v)) else {
                return Ok(None);
            };
            max_exp.push((v, e));
        }
        let Some(max_total) = self.total_degree().checked_sub(d.total_degree()) else {
            return Ok(None);
        };
        let mut rem = self.clone();
        let mut quot = Poly::zero();
        let mut steps = 0usize;
        while !rem.is_zero() {
            // Every step lowers the leading monomial of the remainder, and the quotient's
            // monomials are bounded, so the loop ends; a quotient too large to form is a
            // limit, never "does not divide".
            steps += 1;
            if steps > MAX_TERMS {
                return Err(PolyError::TermLimit);
            }
            budget::tick()?;
            let Some(lt) = rem.leading() else {
                return Ok(None);
            };
            // The leading monomial of the remainder must be divisible by that of `d`.
            let mut qv = Vec::new();
            for (v, e) in lt.vars() {
                qv.push((v, e));
            }
            for (v, e) in &lead_vars {
                let have = lt.exp(*v);
                if have < *e {
                    return Ok(None);
                }
                if let Some(x) = qv.iter_mut().find(|(w, _)| w == v) {
                    x.1 -= e;
                }
            }
            let Some(c) = lt.coeff.div(lead.coeff) else {
                return Ok(None);
            };
            let total: u32 = qv.iter().map(|(_, e)| *e).sum();
            if total > max_total
                || qv.iter().any(|(v, e)| {
                    *e > 0
                        && max_exp
                            .iter()
                            .find(|(w, _)| w == v)
                            .is_none_or(|(_, m)| e > m)
                })
            {
                return Ok(None);
            }
            let t = Poly::monomial(c, &qv)?;
            rem = rem.try_sub(&t.mul(d)?)?;
            quot = quot.try_add(&t)?;
        }
        Ok(Some(quot))
    }

    /// The exact square root in ℚ\[vars\] (up to sign: the root returned has a positive leading
    /// coefficient), when `self` is a perfect square. A limit reads as `None` here; a caller
    /// whose decision rests on the answer must use [`Poly::try_sqrt_exact`].
    pub fn sqrt_exact(&self) -> Option<Poly> {
        self.try_sqrt_exact().ok().flatten()
    }

    /// The exact square root in ℚ\[vars\] (up to sign): `Ok(Some(r))` when `self` is a perfect
    /// square, `Ok(None)` when it is not, and an error when a limit stopped the search (which
    /// then says nothing about squareness).
    pub fn try_sqrt_exact(&self) -> Result<Option<Poly>, PolyError> {
        if self.is_zero() {
            return Ok(Some(Poly::zero()));
        }
        let Some(lt) = self.leading() else {
            return Ok(None);
        };
        let Some(lc) = lt.coeff.sqrt_exact() else {
            return Ok(None);
        };
        let mut lv = Vec::new();
        for (v, e) in lt.vars() {
            if e % 2 != 0 {
                return Ok(None);
            }
            lv.push((v, e / 2));
        }
        let r0 = Poly::monomial(lc.clone(), &lv)?;
        let two_r0 = r0.scale(&Q::int(2));
        let mut root = r0.clone();
        let mut rem = self.try_sub(&r0.mul(&r0)?)?;
        let mut steps = 0usize;
        let bound = self.len() + 8;
        while !rem.is_zero() {
            steps += 1;
            if steps > bound {
                return Ok(None);
            }
            let Some(t) = rem.leading_poly().try_div_exact(&two_r0)? else {
                return Ok(None);
            };
            if t.is_zero() {
                return Ok(None);
            }
            // rem -= 2 root t + t², the change in root².
            let delta = root.scale(&Q::int(2)).try_add(&t)?.mul(&t)?;
            rem = rem.try_sub(&delta)?;
            root = root.try_add(&t)?;
            // The leading term of the remainder must keep decreasing below the root's square.
            if let (Some(rl), Some(sl)) = (rem.leading(), self.leading()) {
                if cmp_words(rl.words, sl.words) == Ordering::Greater {
                    return Ok(None);
                }
            }
        }
        Ok(Some(root))
    }

    /// The leading term as a polynomial.
    fn leading_poly(&self) -> Poly {
        match self.leading() {
            Some(t) => Poly::raw(self.nw, t.words.to_vec(), vec![t.coeff.clone()]).trimmed(),
            None => Poly::zero(),
        }
    }

    fn trimmed(mut self) -> Poly {
        self.trim();
        self
    }

    /// The coefficients, in term order.
    pub fn coeffs(&self) -> &[Q] {
        &self.coeffs
    }

    /// The constant term.
    pub fn constant_term(&self) -> Q {
        match self.terms().last() {
            Some(t) if t.is_constant() => t.coeff.clone(),
            _ => Q::ZERO,
        }
    }
}

impl std::fmt::Debug for Poly {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.is_zero() {
            return write!(f, "0");
        }
        for (i, t) in self.terms().enumerate() {
            if i > 0 {
                write!(f, " + ")?;
            }
            write!(f, "{}", t.coeff)?;
            for (v, e) in t.vars() {
                if e == 1 {
                    write!(f, "·x{v}")?;
                } else {
                    write!(f, "·x{v}^{e}")?;
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn x(v: Var) -> Poly {
        Poly::var(v)
    }

    /// Sums and differences of polynomials whose monomials take different numbers of words
    /// (variables 0 and 9 are in the first and second word), with zero and one on either side:
    /// each is the polynomial built term by term from its terms, and the shared storage of the
    /// constants and of zero is never changed by an operation on a copy.
    #[test]
    fn sums_across_word_widths_and_with_shared_constants() {
        let a = x(0).add(&Poly::int(3)); // x0 + 3: one word
        let b = x(9).mul(&x(0)).unwrap().add(&Poly::int(-3)); // x0·x9 − 3: two words
        let terms = |t: &[(&[(Var, u32)], i64)]| {
            Poly::from_terms(t.iter().map(|(m, c)| (m.to_vec(), Q::int(*c))).collect()).unwrap()
        };
        let sum = terms(&[(&[(0, 1), (9, 1)], 1), (&[(0, 1)], 1)]);
        assert_eq!(a.add(&b), sum);
        assert_eq!(b.add(&a), sum);
        let diff = terms(&[(&[(0, 1), (9, 1)], -1), (&[(0, 1)], 1), (&[], 6)]);
        assert_eq!(a.sub(&b), diff);
        assert_eq!(b.sub(&a), diff.neg());
        assert_eq!(a.sub(&a), Poly::zero());
        assert_eq!(Poly::zero().sub(&b), b.neg());
        assert_eq!(b.add(&Poly::zero()), b);
        assert_eq!(Poly::one().add(&Poly::one()), Poly::int(2));
        assert_eq!(Poly::one().sub(&Poly::one()), Poly::zero());
        let mut n = Poly::one();
        n = n.negated();
        assert_eq!(n, Poly::int(-1));
        assert_eq!(Poly::one().as_constant(), Some(Q::ONE));
        assert!(Poly::zero().is_zero() && Poly::zero().coeffs().is_empty());
        assert_eq!(b.scale(&Q::ONE), b);
    }

    /// `Poly::substitute` at numbers: the value summed in ℚ is the value computed by hand, the
    /// same as substituting one variable at a time (numbers beside kept variables), and the same
    /// as going through an image that is a polynomial.
    #[test]
    fn substituting_numbers_gives_the_polynomials_value() {
        use crate::exact::coeff::Q;
        let c = |n: i64, d: i64| Poly::constant(Q::ratio(n, d));
        let (x, y, z) = (Poly::var(0), Poly::var(1), Poly::var(2));
        let mul = |a: &Poly, b: &Poly| a.mul(b).expect("a small product");
        // p = 3 x² y - x y³/2 + 5 z - 7/3
        let p = mul(&mul(&mul(&c(3, 1), &x), &x), &y)
            .add(&mul(&mul(&mul(&mul(&c(-1, 2), &x), &y), &y), &y))
            .add(&mul(&c(5, 1), &z))
            .add(&c(-7, 3));
        let vals = [Q::ratio(2, 3), Q::ratio(-5, 4), Q::ratio(7, 2)];
        let all = p
            .substitute(&|v| vals.get(v as usize).map(|q| Poly::constant(q.clone())))
            .expect("a substitution");
        let (xv, yv, zv) = (&vals[0], &vals[1], &vals[2]);
        let want = Q::int(3)
            .mul(&xv.pow(2))
            .mul(yv)
            .sub(&xv.mul(&yv.pow(3)).mul(&Q::ratio(1, 2)))
            .add(&Q::int(5).mul(zv))
            .sub(&Q::ratio(7, 3));
        assert_eq!(all, Poly::constant(want));
        let mut step = p.clone();
        for (k, q) in vals.iter().enumerate() {
            step = step
                .substitute(&|v| (v as usize == k).then(|| Poly::constant(q.clone())))
                .expect("a substitution");
        }
        assert_eq!(step, all);
        // y through the polynomial image w - 5/4 (w the variable 3), then w = 0.
        let mixed = p
            .substitute(&|v| match v {
                0 => Some(c(2, 3)),
                1 => Some(Poly::var(3).add(&c(-5, 4))),
                2 => Some(c(7, 2)),
                _ => None,
            })
            .expect("a substitution");
        assert!(mixed.as_constant().is_none());
        let back = mixed
            .substitute(&|v| (v == 3).then(Poly::zero))
            .expect("a substitution");
        assert_eq!(back, all);
    }

    #[test]
    fn canonical_form_is_structural() {
        let a = x(0).add(&x(9)).add(&Poly::int(1));
        let b = Poly::int(1).add(&x(9)).add(&x(0));
        assert_eq!(a, b);
        let c = a.sub(&x(9));
        assert_eq!(c, x(0).add(&Poly::int(1)));
        assert_eq!(c.nw, 1);
        assert!(a.sub(&b).is_zero());
        assert_eq!(a.sub(&b), Poly::zero());
    }

    #[test]
    fn multiplication_expands_and_cancels() {
        // (x + y)(x - y) = x² - y²
        let p = x(0).add(&x(1)).mul(&x(0).sub(&x(1))).unwrap();
        let q = x(0).mul(&x(0)).unwrap().sub(&x(1).mul(&x(1)).unwrap());
        assert_eq!(p, q);
        // across words: variables 3 and 20
        let p = x(3).add(&x(20)).pow(3).unwrap();
        assert_eq!(p.len(), 4);
        assert_eq!(p.degree(20), 3);
    }

    #[test]
    fn exact_division_with_a_long_quotient() {
        // (x¹⁰⁰ - 1)/(x - 1) has a hundred terms, far more than the dividend.
        let one = Poly::one();
        let num = Poly::monomial(Q::ONE, &[(0, 100)]).unwrap().sub(&one);
        let q = num.try_div_exact(&x(0).sub(&one)).unwrap().unwrap();
        assert_eq!(q.len(), 100);
        assert_eq!(q.mul(&x(0).sub(&one)).unwrap(), num);
        // Not a divisor: the degree bounds stop the division.
        assert_eq!(num.try_div_exact(&x(0).add(&x(1))).unwrap(), None);
        assert_eq!(x(0).try_div_exact(&x(0).mul(&x(1)).unwrap()).unwrap(), None);
        assert_eq!(
            num.add(&one)
                .add(&one)
                .try_div_exact(&x(0).sub(&one))
                .unwrap(),
            None
        );
    }

    #[test]
    fn degree_limit_is_an_error() {
        let p = Poly::monomial(Q::ONE, &[(2, 100)]).unwrap();
        assert_eq!(p.mul(&p), Err(PolyError::DegreeLimit));
    }

    #[test]
    fn rational_and_big_coefficients() {
        let half = Poly::constant(Q::ratio(1, 2));
        let p = x(0)
            .scale(&Q::int(i64::MAX))
            .mul(&x(0).scale(&Q::int(i64::MAX)))
            .unwrap();
        assert!(matches!(p.coeffs()[0], Q::Big(_)));
        let r = p.mul(&half).unwrap().mul(&Poly::int(2)).unwrap();
        assert_eq!(r, p);
    }

    #[test]
    fn exact_division_and_square_root() {
        let a = x(0).add(&x(1)).add(&Poly::constant(Q::ratio(1, 3)));
        let b = x(2).sub(&x(0));
        let ab = a.mul(&b).unwrap();
        assert_eq!(ab.div_exact(&b), Some(a.clone()));
        assert_eq!(ab.add(&Poly::int(1)).div_exact(&b), None);
        let sq = a.mul(&a).unwrap();
        let r = sq.sqrt_exact().unwrap();
        assert!(r == a || r == a.neg());
        assert_eq!(sq.add(&x(5)).sqrt_exact(), None);
        assert_eq!(Poly::int(2).sqrt_exact(), None);
        assert_eq!(
            Poly::constant(Q::ratio(9, 4)).sqrt_exact(),
            Some(Poly::constant(Q::ratio(3, 2)))
        );
    }

    /// The heap product on compressed keys agrees with the general hash-map product, for
    /// squares and products, integer, rational and big coefficients, across words.
    #[test]
    fn heap_product_matches_general_product() {
        let mut s = 0x1234_5678_9abc_def0u64;
        let mut rnd = |m: u64| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 33) % m
        };
        for round in 0..200 {
            let mut mk = |terms: usize| {
                let mut p = Poly::zero();
                for _ in 0..terms {
                    let vars: Vec<(Var, u32)> =
                        (0..3).map(|_| (rnd(20) as Var, rnd(4) as u32)).collect();
                    let c = match round % 4 {
                        0 => Q::int(rnd(7) as i64 - 3),
                        1 => Q::ratio(rnd(9) as i64 - 4, rnd(5) as i64 + 1),
                        2 => Q::int(i64::MAX - rnd(3) as i64),
                        _ => Q::from_big(num_rational::BigRational::from_integer(
                            num_bigint::BigInt::from(rnd(1000)) << 80,
                        )),
                    };
                    p = p.add(&Poly::monomial(c, &vars).unwrap());
                }
                p
            };
            let (na, nb) = (1 + (round * 7) % 30, 1 + (round * 13) % 30);
            let a = mk(na);
            let b = mk(nb);
            for (x, y) in [(&a, &b), (&a, &a), (&b, &b)] {
                let nw = x.nw.max(y.nw);
                let (x, y) = if x.len() <= y.len() { (x, y) } else { (y, x) };
                let want = mul_generic(x, y, nw).unwrap();
                let got = x.mul(y).unwrap();
                assert_eq!(got, want, "round {round}");
                assert_eq!(x.clone().mul_owned(y.clone()).unwrap(), want);
            }
        }
        // An exponent that would pass the limit in the product is still an error.
        let p = Poly::monomial(Q::ONE, &[(2, 64)]).unwrap().add(&x(3));
        assert_eq!(p.mul(&p), Err(PolyError::DegreeLimit));
        let q = Poly::monomial(Q::ONE, &[(2, 63)]).unwrap().add(&x(3));
        assert_eq!(q.mul(&q).unwrap().degree(2), 126);
    }

    #[test]
    fn split_and_substitute() {
        // p = 3 x0² x1 + x0 + 5
        let p = Poly::monomial(Q::int(3), &[(0, 2), (1, 1)])
            .unwrap()
            .add(&x(0))
            .add(&Poly::int(5));
        let parts = p.split_var(0);
        assert_eq!(parts.len(), 3);
        assert_eq!(parts[0], Poly::int(5));
        assert_eq!(parts[1], Poly::one());
        assert_eq!(parts[2], x(1).scale(&Q::int(3)));
        let s = p.substitute(&|v| (v == 0).then(|| Poly::int(2))).unwrap();
        assert_eq!(s, x(1).scale(&Q::int(12)).add(&Poly::int(7)));
    }
}
