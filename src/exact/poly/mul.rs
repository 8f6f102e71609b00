//! The multiplication kernels of [`Poly::mul`].
//!
//! A product of polynomials whose monomials fit one to sixteen words accumulates in a hash map
//! keyed by the packed words ([`mul_keyed`]). Before that, [`mul_compressed`] tries a tighter
//! layout, compressed monomials.
//!
//! For one product `a · b` every variable `v` gets a field of just enough bits to hold
//! `deg_a(v) + deg_b(v)`, var 0 in the most significant field, so that a monomial of the
//! product fits one `u64` (or `u128`) whose integer order is the lexicographic order of the
//! packed words. Products of such keys are carry-free additions. The terms of the product are
//! produced in descending order by a heap merge of the rows `a_i · b` (Johnson; Monagan and
//! Pearce), so the inner loop allocates nothing, needs no hashing and no final sort.

use super::*;
use crate::budget::{self, Exceeded};
use std::cmp::Ordering;
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// A small fast hasher for packed monomials.
#[derive(Default, Clone, Copy)]
struct MonoHasher(u64);

impl Hasher for MonoHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.0 = (self.0.rotate_left(5) ^ *b as u64).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
        }
    }
    fn write_u64(&mut self, x: u64) {
        self.0 = (self.0.rotate_left(5) ^ x).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
    fn write_usize(&mut self, x: usize) {
        self.write_u64(x as u64);
    }
}

type MonoMap<K, V> = HashMap<K, V, BuildHasherDefault<MonoHasher>>;

/// A fixed-width monomial key for the multiplication accumulator.
pub(super) trait Key: Copy + Eq + std::hash::Hash + Ord {
    fn load(words: &[u64]) -> Self;
    fn add(self, o: Self) -> Self;
    fn overflowed(&self) -> bool;
    fn store(&self, out: &mut Vec<u64>, nw: usize);
}

impl<const N: usize> Key for [u64; N] {
    #[inline]
    fn load(words: &[u64]) -> Self {
        let mut k = [0u64; N];
        for (d, s) in k.iter_mut().zip(words) {
            *d = *s;
        }
        k
    }
    #[inline]
    fn add(self, o: Self) -> Self {
        let mut k = self;
        for i in 0..N {
            k[i] = k[i].wrapping_add(o[i]);
        }
        k
    }
    #[inline]
    fn overflowed(&self) -> bool {
        self.iter().any(|w| w & GUARD != 0)
    }
    fn store(&self, out: &mut Vec<u64>, nw: usize) {
        out.extend_from_slice(&self[..nw]);
    }
}

/// The bytes one entry of a hash map takes (its key, its value and a control byte).
fn map_entry<K, V>() -> usize {
    std::mem::size_of::<(K, V)>() + 1
}

/// Whether a hash-map accumulator of `len` entries (room for `cap`) may take the `row` entries
/// of the next row: the table doubled if it must grow, and the polynomial it becomes; and
/// whether the statement has time left.
fn table_fits(
    len: usize,
    cap: usize,
    row: usize,
    entry: usize,
    nw: usize,
) -> Result<(), PolyError> {
    let after = len.saturating_add(row);
    let table = if after > cap {
        after.max(cap.saturating_mul(2))
    } else {
        0
    };
    budget::reserve(
        table
            .saturating_mul(entry)
            .saturating_mul(8)
            .saturating_div(7)
            .saturating_add(term_bytes(after, nw)),
    )?;
    budget::check_time()?;
    Ok(())
}

pub(super) fn mul_keyed<K: Key>(a: &Poly, b: &Poly, nw: usize) -> Result<Poly, PolyError> {
    let ka: Vec<K> = (0..a.len())
        .map(|i| K::load(&a.exps[i * a.nw..(i + 1) * a.nw]))
        .collect();
    let kb: Vec<K> = (0..b.len())
        .map(|i| K::load(&b.exps[i * b.nw..(i + 1) * b.nw]))
        .collect();
    let cap = (a.len() * b.len()).min(1 << 16);
    let small_ints = |p: &Poly| p.coeffs.iter().all(|c| matches!(c, Q::Small(_, 1)));
    if small_ints(a) && small_ints(b) {
        let ia: Vec<i64> = a
            .coeffs
            .iter()
            .map(|c| if let Q::Small(n, _) = c { *n } else { 0 })
            .collect();
        let ib: Vec<i64> = b
            .coeffs
            .iter()
            .map(|c| if let Q::Small(n, _) = c { *n } else { 0 })
            .collect();
        let mut acc: MonoMap<K, i128> = MonoMap::with_capacity_and_hasher(cap, Default::default());
        let mut ok = true;
        'outer: for (x, cx) in ka.iter().zip(&ia) {
            for (y, cy) in kb.iter().zip(&ib) {
                let m = x.add(*y);
                if m.overflowed() {
                    return Err(PolyError::DegreeLimit);
                }
                let p = *cx as i128 * *cy as i128;
                let e = acc.entry(m).or_insert(0);
                match e.checked_add(p) {
                    Some(s) => *e = s,
                    None => {
                        ok = false;
                        break 'outer;
                    }
                }
            }
            if acc.len() > MAX_TERMS {
                return Err(PolyError::TermLimit);
            }
            table_fits(
                acc.len(),
                acc.capacity(),
                kb.len(),
                map_entry::<K, i128>(),
                nw,
            )?;
        }
        if ok {
            let mut items: Vec<(K, i128)> = acc.into_iter().filter(|(_, c)| *c != 0).collect();
            items.sort_unstable_by_key(|x| std::cmp::Reverse(x.0));
            let mut exps = Vec::with_capacity(items.len() * nw);
            let mut coeffs = Vec::with_capacity(items.len());
            for (k, c) in items {
                k.store(&mut exps, nw);
                coeffs.push(match i64::try_from(c) {
                    Ok(c) => Q::Small(c, 1),
                    Err(_) => Q::from_big(num_rational::BigRational::from_integer(c.into())),
                });
            }
            let mut p = Poly::raw(nw, exps, coeffs);
            p.trim();
            return Ok(p);
        }
    }
    let mut acc: MonoMap<K, Q> = MonoMap::with_capacity_and_hasher(cap, Default::default());
    for (x, cx) in ka.iter().zip(a.coeffs.iter()) {
        for (y, cy) in kb.iter().zip(b.coeffs.iter()) {
            let m = x.add(*y);
            if m.overflowed() {
                return Err(PolyError::DegreeLimit);
            }
            let p = cx.mul(cy);
            let e = acc.entry(m).or_insert(Q::ZERO);
            *e = e.add(&p);
        }
        if acc.len() > MAX_TERMS {
            return Err(PolyError::TermLimit);
        }
        table_fits(acc.len(), acc.capacity(), kb.len(), map_entry::<K, Q>(), nw)?;
    }
    let mut items: Vec<(K, Q)> = acc.into_iter().filter(|(_, c)| !c.is_zero()).collect();
    items.sort_unstable_by_key(|x| std::cmp::Reverse(x.0));
    let mut exps = Vec::with_capacity(items.len() * nw);
    let mut coeffs = Vec::with_capacity(items.len());
    for (k, c) in items {
        k.store(&mut exps, nw);
        coeffs.push(c);
    }
    let mut p = Poly::raw(nw, exps, coeffs);
    p.trim();
    Ok(p)
}

/// An unsigned integer holding a compressed monomial.
trait CKey: Copy + Ord + Eq + std::ops::Add<Output = Self> {
    const BITS: u32;
    const ZERO: Self;
    fn from_field(e: u64, shift: u32) -> Self;
    fn field(self, shift: u32, mask: u64) -> u64;
}

impl CKey for u64 {
    const BITS: u32 = 64;
    const ZERO: Self = 0;
    #[inline(always)]
    fn from_field(e: u64, shift: u32) -> Self {
        e << shift
    }
    #[inline(always)]
    fn field(self, shift: u32, mask: u64) -> u64 {
        (self >> shift) & mask
    }
}

impl CKey for u128 {
    const BITS: u32 = 128;
    const ZERO: Self = 0;
    #[inline(always)]
    fn from_field(e: u64, shift: u32) -> Self {
        (e as u128) << shift
    }
    #[inline(always)]
    fn field(self, shift: u32, mask: u64) -> u64 {
        ((self >> shift) as u64) & mask
    }
}

/// One variable's place in the packed words and in the compressed key.
#[derive(Clone, Copy)]
struct Field {
    word: usize,
    byte_shift: u32,
    key_shift: u32,
    mask: u64,
}

/// The largest exponent of each variable (`nw * 8` entries).
fn degree_bounds(p: &Poly, nw: usize) -> Vec<u8> {
    let mut out = vec![0u8; nw * 8];
    for i in 0..p.len() {
        for (wi, w) in p.exps[i * p.nw..(i + 1) * p.nw].iter().enumerate() {
            if *w == 0 {
                continue;
            }
            let bytes = w.to_be_bytes();
            let dst = &mut out[wi * 8..wi * 8 + 8];
            for (d, b) in dst.iter_mut().zip(bytes) {
                *d = (*d).max(b);
            }
        }
    }
    out
}

/// The fields for the product of polynomials with these degree bounds, and the number of
/// key bits, or `None` when an exponent could pass [`MAX_EXPONENT`] (the general path then
/// reports it exactly).
fn plan_fields(da: &[u8], db: &[u8]) -> Option<(Vec<Field>, u32)> {
    let mut widths = Vec::new();
    let mut total = 0u32;
    for (v, (x, y)) in da.iter().zip(db).enumerate() {
        let d = *x as u32 + *y as u32;
        if d == 0 {
            continue;
        }
        if d > MAX_EXPONENT {
            return None;
        }
        let bits = 32 - d.leading_zeros();
        widths.push((v, bits));
        total += bits;
    }
    let mut fields = Vec::with_capacity(widths.len());
    let mut used = 0u32;
    for (v, bits) in widths {
        used += bits;
        fields.push(Field {
            word: v / 8,
            byte_shift: 8 * (7 - (v % 8) as u32),
            key_shift: total - used,
            mask: (1u64 << bits) - 1,
        });
    }
    Some((fields, total))
}

fn compress<K: CKey>(p: &Poly, fields: &[Field]) -> Vec<K> {
    let mut out = Vec::with_capacity(p.len());
    for i in 0..p.len() {
        let t = &p.exps[i * p.nw..(i + 1) * p.nw];
        let mut k = K::ZERO;
        for f in fields {
            if let Some(w) = t.get(f.word) {
                let e = (w >> f.byte_shift) & 0x7f;
                k = k + K::from_field(e, f.key_shift);
            }
        }
        out.push(k);
    }
    out
}

/// A heap entry: the product of term `i` of the row polynomial and term `j` of the other.
#[derive(Clone, Copy)]
struct HeapEntry<K> {
    key: K,
    i: u32,
    j: u32,
}

impl<K: Ord> PartialEq for HeapEntry<K> {
    fn eq(&self, o: &Self) -> bool {
        self.key == o.key
    }
}
impl<K: Ord> Eq for HeapEntry<K> {}
impl<K: Ord> PartialOrd for HeapEntry<K> {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl<K: Ord> Ord for HeapEntry<K> {
    #[inline(always)]
    fn cmp(&self, o: &Self) -> Ordering {
        self.key.cmp(&o.key)
    }
}

/// Receives the products grouped by monomial, in descending order.
trait Sink<K> {
    /// Adds `c_i c_j` (twice that when `double`).
    fn term(&mut self, i: usize, j: usize, double: bool);
    /// Ends the group of monomial `k`; `false` stops the multiplication.
    fn flush(&mut self, k: K) -> bool;
    /// Stops the multiplication because the statement exceeded a limit.
    fn interrupt(&mut self, e: Exceeded);
}

/// How many monomials of a product are produced between two checks of the budget.
const POLL_EVERY: usize = 1 << 12;

/// Whether the storage of a product may grow from `cap` terms to twice that: the sink's
/// buffers (`sink_bytes` a term) and the polynomial they become.
pub(super) fn grow_fits(cap: usize, sink_bytes: usize, nw: usize) -> Result<(), Exceeded> {
    let n = cap.max(64).saturating_mul(2);
    budget::reserve(
        n.saturating_mul(sink_bytes)
            .saturating_add(term_bytes(n, nw)),
    )
}

/// Runs the heap merge of `a · b` (`square`: `a · a` over the pairs `i ≤ j`, each off-diagonal
/// pair counted twice). Returns `false` when the sink stopped it.
fn heap_mul<K: CKey, S: Sink<K>>(ka: &[K], kb: &[K], square: bool, sink: &mut S) -> bool {
    let n = ka.len();
    let m = kb.len();
    if n == 0 || m == 0 {
        return true;
    }
    let mut heap: std::collections::BinaryHeap<HeapEntry<K>> =
        std::collections::BinaryHeap::with_capacity(n.min(1 << 16));
    heap.push(HeapEntry {
        key: ka[0] + kb[0],
        i: 0,
        j: 0,
    });
    let mut groups = 0usize;
    while let Some(top) = heap.peek() {
        let k = top.key;
        groups += 1;
        if groups.is_multiple_of(POLL_EVERY) {
            if let Err(e) = budget::check() {
                sink.interrupt(e);
                return false;
            }
        }
        loop {
            let next_row = {
                let Some(mut t) = heap.peek_mut() else { break };
                if t.key != k {
                    break;
                }
                let (i, j) = (t.i as usize, t.j as usize);
                sink.term(i, j, square && i != j);
                if j + 1 < m {
                    t.j += 1;
                    t.key = ka[i] + kb[j + 1];
                } else {
                    std::collections::binary_heap::PeekMut::pop(t);
                }
                // Row i + 1 starts once the entry that dominates its first product is taken.
                let start = if square {
                    j == i + 1
                } else {
                    j == 0 && i + 1 < n
                };
                start.then_some(i + 1)
            };
            if let Some(r) = next_row {
                let c = if square { r } else { 0 };
                heap.push(HeapEntry {
                    key: ka[r] + kb[c],
                    i: r as u32,
                    j: c as u32,
                });
            }
        }
        if !sink.flush(k) {
            return false;
        }
    }
    true
}

/// Why a sink stopped.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Stop {
    None,
    Overflow,
    Terms,
    Budget(Exceeded),
}

/// Integer coefficients accumulated exactly in `i128`.
struct IntSink<'a, K> {
    ca: &'a [i64],
    cb: &'a [i64],
    sum: i128,
    ok: bool,
    distinct: usize,
    keys: Vec<K>,
    sums: Vec<i128>,
    stop: Stop,
    nw: usize,
}

impl<K: CKey> Sink<K> for IntSink<'_, K> {
    #[inline(always)]
    fn term(&mut self, i: usize, j: usize, double: bool) {
        let p = self.ca[i] as i128 * self.cb[j] as i128;
        let p = if double { p.checked_mul(2) } else { Some(p) };
        match p.and_then(|p| self.sum.checked_add(p)) {
            Some(s) => self.sum = s,
            None => self.ok = false,
        }
    }
    #[inline(always)]
    fn flush(&mut self, k: K) -> bool {
        if !self.ok {
            self.stop = Stop::Overflow;
            return false;
        }
        self.distinct += 1;
        if self.distinct > MAX_TERMS {
            self.stop = Stop::Terms;
            return false;
        }
        if self.sum != 0 {
            if self.keys.len() == self.keys.capacity() {
                let per = std::mem::size_of::<K>() + std::mem::size_of::<i128>();
                if let Err(e) = grow_fits(self.keys.capacity(), per, self.nw) {
                    self.stop = Stop::Budget(e);
                    return false;
                }
            }
            self.keys.push(k);
            self.sums.push(self.sum);
        }
        self.sum = 0;
        true
    }
    fn interrupt(&mut self, e: Exceeded) {
        self.stop = Stop::Budget(e);
    }
}

/// General rational coefficients.
struct QSink<'a, K> {
    ca: &'a [Q],
    cb: &'a [Q],
    sum: Q,
    distinct: usize,
    keys: Vec<K>,
    coeffs: Vec<Q>,
    stop: Stop,
    nw: usize,
}

impl<K: CKey> Sink<K> for QSink<'_, K> {
    fn term(&mut self, i: usize, j: usize, double: bool) {
        let p = self.ca[i].mul(&self.cb[j]);
        self.sum = self.sum.add(&p);
        if double {
            self.sum = self.sum.add(&p);
        }
    }
    fn flush(&mut self, k: K) -> bool {
        self.distinct += 1;
        if self.distinct > MAX_TERMS {
            self.stop = Stop::Terms;
            return false;
        }
        let s = std::mem::replace(&mut self.sum, Q::ZERO);
        if !s.is_zero() {
            if self.keys.len() == self.keys.capacity() {
                let per = std::mem::size_of::<K>() + std::mem::size_of::<Q>();
                if let Err(e) = grow_fits(self.keys.capacity(), per, self.nw) {
                    self.stop = Stop::Budget(e);
                    return false;
                }
            }
            self.keys.push(k);
            self.coeffs.push(s);
        }
        true
    }
    fn interrupt(&mut self, e: Exceeded) {
        self.stop = Stop::Budget(e);
    }
}

/// `p = P / d` with integer `P` in `i64` and `d` in `i64`, when the coefficients are small.
fn integer_form(p: &Poly) -> Option<(Vec<i64>, i64)> {
    let mut den: i64 = 1;
    for c in p.coeffs.iter() {
        let Q::Small(_, d) = c else { return None };
        if *d != 1 {
            let g = num_integer::Integer::gcd(&den, d);
            den = (den / g).checked_mul(*d)?;
        }
    }
    let mut out = Vec::with_capacity(p.len());
    for c in p.coeffs.iter() {
        let Q::Small(n, d) = c else { return None };
        out.push(n.checked_mul(den / d)?);
    }
    Some((out, den))
}

fn expand_keys<K: CKey>(keys: &[K], fields: &[Field], nw: usize) -> Vec<u64> {
    let mut exps = vec![0u64; keys.len() * nw];
    for (k, dst) in keys.iter().zip(exps.chunks_exact_mut(nw.max(1))) {
        for f in fields {
            dst[f.word] |= k.field(f.key_shift, f.mask) << f.byte_shift;
        }
    }
    exps
}

/// The product through compressed keys, or `None` when they do not apply.
pub(super) fn mul_compressed(a: &Poly, b: &Poly, nw: usize) -> Option<Result<Poly, PolyError>> {
    let square = a == b;
    let da = degree_bounds(a, nw);
    let db = if square {
        da.clone()
    } else {
        degree_bounds(b, nw)
    };
    let (fields, bits) = plan_fields(&da, &db)?;
    if bits <= 64 {
        Some(mul_compressed_k::<u64>(a, b, nw, &fields, square))
    } else if bits <= 128 {
        Some(mul_compressed_k::<u128>(a, b, nw, &fields, square))
    } else {
        None
    }
}

fn mul_compressed_k<K: CKey>(
    a: &Poly,
    b: &Poly,
    nw: usize,
    fields: &[Field],
    square: bool,
) -> Result<Poly, PolyError> {
    debug_assert!(fields.iter().all(|f| f.key_shift < K::BITS));
    let ka: Vec<K> = compress(a, fields);
    let kb: Vec<K> = if square {
        ka.clone()
    } else {
        compress(b, fields)
    };
    let finish = |keys: Vec<K>, coeffs: Vec<Q>| {
        let exps = expand_keys(&keys, fields, nw);
        let mut p = Poly::raw(nw, exps, coeffs);
        p.trim();
        p
    };
    let ia = integer_form(a);
    let ib = if square { ia.clone() } else { integer_form(b) };
    if let (Some((ia, dena)), Some((ib, denb))) = (ia, ib) {
        let mut sink = IntSink {
            ca: &ia,
            cb: &ib,
            sum: 0,
            ok: true,
            distinct: 0,
            keys: Vec::new(),
            sums: Vec::new(),
            stop: Stop::None,
            nw,
        };
        let done = heap_mul(&ka, &kb, square, &mut sink);
        if done {
            let den = dena as i128 * denb as i128;
            let coeffs: Vec<Q> = sink
                .sums
                .iter()
                .map(|s| {
                    if den == 1 {
                        match i64::try_from(*s) {
                            Ok(c) => Q::Small(c, 1),
                            Err(_) => {
                                Q::from_big(num_rational::BigRational::from_integer((*s).into()))
                            }
                        }
                    } else {
                        Q::from_i128(*s, den)
                    }
                })
                .collect();
            return Ok(finish(sink.keys, coeffs));
        }
        match sink.stop {
            Stop::Terms => return Err(PolyError::TermLimit),
            Stop::Budget(e) => return Err(e.into()),
            Stop::None | Stop::Overflow => {}
        }
    }
    let mut sink = QSink {
        ca: &a.coeffs,
        cb: &b.coeffs,
        sum: Q::ZERO,
        distinct: 0,
        keys: Vec::new(),
        coeffs: Vec::new(),
        stop: Stop::None,
        nw,
    };
    if !heap_mul(&ka, &kb, square, &mut sink) {
        return Err(match sink.stop {
            Stop::Budget(e) => e.into(),
            _ => PolyError::TermLimit,
        });
    }
    Ok(finish(sink.keys, sink.coeffs))
}

/// `p · t` for a one-term `t`: the order of the terms is kept and nothing combines.
pub(super) fn mul_by_term(p: &Poly, t: &Poly, nw: usize) -> Result<Poly, PolyError> {
    budget::reserve(term_bytes(p.len(), nw))?;
    let mut tw = vec![0u64; nw];
    tw[..t.nw].copy_from_slice(&t.exps[..t.nw]);
    let mut exps = Vec::with_capacity(p.len() * nw);
    let mut bad = 0u64;
    for i in 0..p.len() {
        let src = &p.exps[i * p.nw..(i + 1) * p.nw];
        for (w, x) in tw.iter().enumerate() {
            let y = src.get(w).copied().unwrap_or(0).wrapping_add(*x);
            bad |= y;
            exps.push(y);
        }
    }
    if bad & GUARD != 0 {
        return Err(PolyError::DegreeLimit);
    }
    let c = &t.coeffs[0];
    let coeffs = if c.is_one() {
        p.coeffs.clone()
    } else {
        store(p.coeffs.iter().map(|x| x.mul(c)).collect())
    };
    let mut out = Poly {
        nw,
        exps: exps_store(exps),
        coeffs,
    };
    out.trim();
    Ok(out)
}

pub(super) fn mul_generic(a: &Poly, b: &Poly, nw: usize) -> Result<Poly, PolyError> {
    let pad = |p: &Poly, i: usize| {
        let mut w = p.exps[i * p.nw..(i + 1) * p.nw].to_vec();
        w.resize(nw, 0);
        w
    };
    let mut acc: MonoMap<Vec<u64>, Q> = MonoMap::default();
    for i in 0..a.len() {
        let wa = pad(a, i);
        for j in 0..b.len() {
            let wb = pad(b, j);
            let m: Vec<u64> = wa
                .iter()
                .zip(&wb)
                .map(|(x, y)| x.wrapping_add(*y))
                .collect();
            if m.iter().any(|w| w & GUARD != 0) {
                return Err(PolyError::DegreeLimit);
            }
            let e = acc.entry(m).or_insert(Q::ZERO);
            *e = e.add(&a.coeffs[i].mul(&b.coeffs[j]));
        }
        if acc.len() > MAX_TERMS {
            return Err(PolyError::TermLimit);
        }
        // Each key is a vector of its own.
        let entry = map_entry::<Vec<u64>, Q>() + nw * 8 + 16;
        table_fits(acc.len(), acc.capacity(), b.len(), entry, nw)?;
    }
    let items: Vec<(Vec<u64>, Q)> = acc.into_iter().filter(|(_, c)| !c.is_zero()).collect();
    Ok(Poly::from_raw(nw, items))
}
