//! Exact linear algebra over ℚ for certificates: sparse Gauss–Jordan elimination (the affine
//! space of Gram matrices) and the `L D Lᵀ` factorisation that decides positive
//! semidefiniteness.

use crate::exact::coeff::Q;
use std::collections::BTreeMap;

/// The solution set of a linear system `A x = b`: a particular solution and the free columns,
/// `x_pivot(r) = rhs_r - Σ_c row_r[c] x_c` over the free columns `c`.
#[derive(Clone, Debug)]
pub struct Affine {
    /// The number of unknowns.
    pub n: usize,
    /// For each pivot row: its pivot column, the coefficients of free columns, the right side.
    pub rows: Vec<(usize, BTreeMap<usize, Q>, Q)>,
    /// The free columns, in increasing order.
    pub free: Vec<usize>,
}

/// The cost of one exact operation relative to one floating-point operation: a rational
/// product or sum reduces its result by a greatest common divisor, which even for one-word
/// numbers costs dozens of machine operations.
const EXACT_OP: u64 = 8;

/// The cost of one product (with its reduction) of rationals of `bits` binary digits
/// together, in the units of a search's work budget: [`EXACT_OP`] times the square of the
/// size in words.
fn op_cost(bits: u64) -> u64 {
    let words = bits / 64 + 1;
    EXACT_OP.saturating_mul(words).saturating_mul(words)
}

impl Affine {
    /// The work of [`Affine::point`] at `y`: each product weighted by the square of the size
    /// of its numbers in words.
    pub fn point_work(&self, y: &[Q]) -> u64 {
        let ybits = y.iter().map(Q::bits).max().unwrap_or(0);
        self.rows
            .iter()
            .map(|(_, row, rhs)| {
                let abits = row.values().map(Q::bits).max().unwrap_or(0);
                let words = (abits + ybits + rhs.bits()) / 64 + 1;
                (row.len() as u64 + 1).saturating_mul(words * words)
            })
            .fold(0u64, u64::saturating_add)
            .max(1)
    }

    /// The unknowns for the given values of the free columns (in the order of `free`).
    pub fn point(&self, y: &[Q]) -> Vec<Q> {
        let mut x = vec![Q::ZERO; self.n];
        for (c, v) in self.free.iter().zip(y) {
            x[*c] = v.clone();
        }
        let idx: BTreeMap<usize, usize> =
            self.free.iter().enumerate().map(|(i, c)| (*c, i)).collect();
        for (p, row, rhs) in &self.rows {
            let mut v = rhs.clone();
            for (c, a) in row {
                if let Some(i) = idx.get(c) {
                    if let Some(yc) = y.get(*i) {
                        if !yc.is_zero() {
                            v = v.sub(&a.mul(yc));
                        }
                    }
                }
            }
            x[*p] = v;
        }
        x
    }
}

/// Solves `A x = b` for sparse rows `A` (`(column, coefficient)` maps); `None` when the system
/// is inconsistent.
pub fn solve(n: usize, rows: Vec<(BTreeMap<usize, Q>, Q)>) -> Option<Affine> {
    let mut rows: Vec<(BTreeMap<usize, Q>, Q)> = rows
        .into_iter()
        .filter(|(r, b)| !r.is_empty() || !b.is_zero())
        .collect();
    // Short rows first: they are pivoted with the least fill-in.
    rows.sort_by_key(|(r, _)| r.len());
    let mut done: Vec<(usize, BTreeMap<usize, Q>, Q)> = Vec::new();
    // Which finished rows mention a column.
    let mut pending = rows;
    while let Some((row, rhs)) = pending.first().cloned() {
        pending.remove(0);
        // Reduce by the finished pivots (they never mention one another's pivots).
        let mut row = row;
        let mut rhs = rhs;
        for (p, prow, prhs) in &done {
            if let Some(a) = row.remove(p) {
                for (c, v) in prow {
                    let e = row.entry(*c).or_insert(Q::ZERO);
                    *e = e.sub(&a.mul(v));
                    if e.is_zero() {
                        row.remove(c);
                    }
                }
                rhs = rhs.sub(&a.mul(prhs));
            }
        }
        if row.is_empty() {
            if !rhs.is_zero() {
                return None;
            }
            continue;
        }
        // The pivot: the column with the simplest coefficient.
        let (pc, pa) = row
            .iter()
            .min_by_key(|(_, a)| if a.is_one() || a.neg().is_one() { 0 } else { 1 })
            .map(|(c, a)| (*c, a.clone()))?;
        let inv = pa.inv()?;
        row.remove(&pc);
        let row: BTreeMap<usize, Q> = row.into_iter().map(|(c, a)| (c, a.mul(&inv))).collect();
        let rhs = rhs.mul(&inv);
        // Eliminate the pivot from the finished rows.
        for (_, prow, prhs) in done.iter_mut() {
            if let Some(a) = prow.remove(&pc) {
                for (c, v) in &row {
                    let e = prow.entry(*c).or_insert(Q::ZERO);
                    *e = e.sub(&a.mul(v));
                    if e.is_zero() {
                        prow.remove(c);
                    }
                }
                *prhs = prhs.sub(&a.mul(&rhs));
            }
        }
        done.push((pc, row, rhs));
    }
    let pivots: std::collections::BTreeSet<usize> = done.iter().map(|(p, _, _)| *p).collect();
    let free = (0..n).filter(|c| !pivots.contains(c)).collect();
    Some(Affine {
        n,
        rows: done,
        free,
    })
}

/// A factorisation `L D Lᵀ`: each pivot with its column of `L`.
type Ldl = Vec<(Q, Vec<Q>)>;

/// `A = L D Lᵀ` for a symmetric rational matrix, when `A` is positive semidefinite: the pivots
/// `d_k ≥ 0` and the columns of the unit lower triangular `L`. `None` when `A` is not
/// positive semidefinite.
#[cfg(test)]
pub fn ldl(a: &[Vec<Q>]) -> Option<Ldl> {
    ldl_within(a, &mut |_| true).ok().flatten()
}

/// [`ldl`] that pays for its work as it goes: before each pivot's updates it asks `charge`
/// for their cost (the number of entry updates times [`op_cost`] of the sizes of the entries
/// involved), and stops with `Err(())` when `charge` refuses, so that eliminations whose
/// entries grow large are bounded by a deterministic budget, not by the clock.
#[allow(clippy::result_unit_err)]
pub fn ldl_within(a: &[Vec<Q>], charge: &mut dyn FnMut(u64) -> bool) -> Result<Option<Ldl>, ()> {
    let n = a.len();
    let mut m: Vec<Vec<Q>> = a.to_vec();
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        let Some(d) = m.get(k).and_then(|r| r.get(k)).cloned() else {
            return Ok(None);
        };
        if d.signum() < 0 {
            return Ok(None);
        }
        let mut col = vec![Q::ZERO; n];
        col[k] = Q::ONE;
        if d.is_zero() {
            // A zero pivot needs a zero row.
            if (k + 1..n).any(|i| !m[i][k].is_zero()) {
                return Ok(None);
            }
            out.push((d, col));
            continue;
        }
        let Some(inv) = d.inv() else {
            return Ok(None);
        };
        let below = (n - k - 1) as u64;
        let bits = (k..n)
            .flat_map(|i| m[i][k..n].iter().map(Q::bits))
            .max()
            .unwrap_or(0);
        // The column's quotients and the updates of the trailing triangle, each a product of
        // two quotients and the pivot (whose sizes add up) and a difference.
        let work = (below + below * (below + 1) / 2 + 1).saturating_mul(op_cost(2 * bits));
        if !charge(work) {
            return Err(());
        }
        for i in k + 1..n {
            col[i] = m[i][k].mul(&inv);
        }
        for i in k + 1..n {
            if col[i].is_zero() {
                continue;
            }
            for j in k + 1..=i {
                if col[j].is_zero() {
                    continue;
                }
                let v = m[i][j].sub(&col[i].mul(&col[j]).mul(&d));
                m[i][j] = v.clone();
                m[j][i] = v;
            }
        }
        out.push((d, col));
    }
    Ok(Some(out))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(n: i64) -> Q {
        Q::int(n)
    }

    #[test]
    fn ldl_decides_semidefiniteness() {
        // [[1, -1], [-1, 1]] = (1, -1)ᵀ (1, -1): semidefinite.
        let a = vec![vec![q(1), q(-1)], vec![q(-1), q(1)]];
        let f = ldl(&a).expect("psd");
        assert_eq!(f[0].0, q(1));
        assert_eq!(f[1].0, q(0));
        // [[1, 2], [2, 1]] has eigenvalue -1.
        assert!(ldl(&[vec![q(1), q(2)], vec![q(2), q(1)]]).is_none());
        // A zero pivot with a nonzero row below is not semidefinite.
        assert!(ldl(&[vec![q(0), q(1)], vec![q(1), q(5)]]).is_none());
    }

    #[test]
    fn solve_finds_the_affine_space() {
        // x0 + x1 = 2, x1 - x2 = 1.
        let rows = vec![
            (BTreeMap::from([(0, q(1)), (1, q(1))]), q(2)),
            (BTreeMap::from([(1, q(1)), (2, q(-1))]), q(1)),
        ];
        let a = solve(3, rows).expect("consistent");
        assert_eq!(a.free.len(), 1);
        for t in [-2, 0, 3] {
            let x = a.point(&[q(t)]);
            assert_eq!(x[0].add(&x[1]), q(2));
            assert_eq!(x[1].sub(&x[2]), q(1));
        }
        // x0 = 1, x0 = 2 is inconsistent.
        let bad = vec![
            (BTreeMap::from([(0, q(1))]), q(1)),
            (BTreeMap::from([(0, q(1))]), q(2)),
        ];
        assert!(solve(1, bad).is_none());
    }
}
