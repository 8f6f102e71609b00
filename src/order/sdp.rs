//! A small dense barrier method for semidefinite feasibility, in `f64`.
//!
//! The problem is an affine family of block-diagonal symmetric matrices
//! `G(y) = G0 + Σ y_k N_k`; the method maximises the margin `t` with `G(y) - t I ⪰ 0` (and
//! `tr G(y) ≤ R`, so that the barrier is bounded) along the central path of
//! `-η t - Σ log det(G_b(y) - t I) - log(R - tr G(y))`, increasing `η`. Nothing it computes
//! decides anything: its points are only candidates, which the caller rounds to rationals and
//! checks exactly.

use nalgebra::DMatrix;

/// One direction `N_k`: symmetric entries `(block, i, j, value)` with `i ≤ j`; an off-diagonal
/// entry stands for both `(i, j)` and `(j, i)`.
pub type Direction = Vec<(usize, usize, usize, f64)>;

/// An affine family of block-diagonal symmetric matrices.
#[derive(Clone, Debug)]
pub struct Family {
    /// The constant part, one matrix per block.
    pub g0: Vec<DMatrix<f64>>,
    /// The directions.
    pub dirs: Vec<Direction>,
}

/// The outcome of the margin maximisation.
#[derive(Clone, Debug)]
pub struct Margin {
    /// The last point.
    pub y: Vec<f64>,
    /// Its margin (least eigenvalue bound).
    pub t: f64,
    /// Whether the method concluded that no positive margin exists (up to floating point).
    pub infeasible: bool,
}

/// `(a, b, coefficient)` ordered pairs of a symmetric unit entry.
fn pairs(i: usize, j: usize) -> [(usize, usize, f64); 2] {
    if i == j {
        [(i, i, 1.0), (i, i, 0.0)]
    } else {
        [(i, j, 1.0), (j, i, 1.0)]
    }
}

fn matrices(f: &Family, y: &[f64], t: f64) -> Vec<DMatrix<f64>> {
    let mut s: Vec<DMatrix<f64>> = f.g0.clone();
    for (k, d) in f.dirs.iter().enumerate() {
        let yk = y.get(k).copied().unwrap_or(0.0);
        if yk == 0.0 {
            continue;
        }
        for &(b, i, j, v) in d {
            if let Some(m) = s.get_mut(b) {
                m[(i, j)] += yk * v;
                if i != j {
                    m[(j, i)] += yk * v;
                }
            }
        }
    }
    for m in &mut s {
        let n = m.nrows();
        for i in 0..n {
            m[(i, i)] -= t;
        }
    }
    s
}

/// The matrices `G_b(y)` of a family.
pub fn evaluate(f: &Family, y: &[f64]) -> Vec<DMatrix<f64>> {
    matrices(f, y, 0.0)
}

fn trace_coeffs(f: &Family) -> (f64, Vec<f64>) {
    let t0: f64 = f.g0.iter().map(|m| m.trace()).sum();
    let c = f
        .dirs
        .iter()
        .map(|d| {
            d.iter()
                .filter(|(_, i, j, _)| i == j)
                .map(|(_, _, _, v)| *v)
                .sum()
        })
        .collect();
    (t0, c)
}

/// `-Σ log det S_b`, or `None` when some block is not positive definite.
fn neg_logdet(s: &[DMatrix<f64>]) -> Option<f64> {
    let mut out = 0.0;
    for m in s {
        if m.nrows() == 0 {
            continue;
        }
        let ch = m.clone().cholesky()?;
        let l = ch.l();
        for i in 0..m.nrows() {
            let d = l[(i, i)];
            if d.is_nan() || d <= 0.0 || !d.is_finite() {
                return None;
            }
            out -= 2.0 * d.ln();
        }
    }
    Some(out)
}

/// Maximises the margin. `accept` is offered every point with a positive margin (after each
/// centring); when it returns `true` the method stops there.
pub fn maximise_margin(
    f: &Family,
    mut accept: impl FnMut(&[f64], f64) -> bool,
    stop: &dyn Fn() -> bool,
) -> Margin {
    let k = f.dirs.len();
    let m_total: usize = f.g0.iter().map(|m| m.nrows()).sum();
    let (tr0, tc) = trace_coeffs(f);
    let mut y = vec![0.0; k];
    let s0 = matrices(f, &y, 0.0);
    let mut lmin = f64::INFINITY;
    for m in &s0 {
        if m.nrows() > 0 {
            let e = m.clone().symmetric_eigenvalues();
            lmin = lmin.min(e.iter().cloned().fold(f64::INFINITY, f64::min));
        }
    }
    if !lmin.is_finite() {
        return Margin {
            y,
            t: 0.0,
            infeasible: true,
        };
    }
    let scale =
        f.g0.iter()
            .flat_map(|m| m.iter().map(|x| x.abs()))
            .fold(1.0f64, f64::max);
    let r_bound = 100.0 * (m_total as f64 + 1.0) * scale + tr0.abs() * 10.0;
    let mut t = lmin - 1.0;
    let mut eta = 1.0 / scale;
    let nvar = k + 1;
    let phi = |y: &[f64], t: f64, eta: f64| -> Option<f64> {
        let s = matrices(f, y, t);
        let ld = neg_logdet(&s)?;
        let tr: f64 = tr0 + y.iter().zip(&tc).map(|(a, b)| a * b).sum::<f64>();
        let slack = r_bound - tr;
        if slack.is_nan() || slack <= 0.0 {
            return None;
        }
        Some(-eta * t + ld - slack.ln())
    };
    for _outer in 0..40 {
        for _inner in 0..60 {
            if stop() {
                return Margin {
                    y,
                    t,
                    infeasible: false,
                };
            }
            let s = matrices(f, &y, t);
            let mut z = Vec::with_capacity(s.len());
            for m in &s {
                match m.clone().try_inverse() {
                    Some(inv) => z.push(inv),
                    None => {
                        return Margin {
                            y,
                            t,
                            infeasible: false,
                        }
                    }
                }
            }
            let z2: Vec<DMatrix<f64>> = z.iter().map(|m| m * m).collect();
            let tr: f64 = tr0 + y.iter().zip(&tc).map(|(a, b)| a * b).sum::<f64>();
            let slack = r_bound - tr;
            let mut g = vec![0.0; nvar];
            let mut h = DMatrix::<f64>::zeros(nvar, nvar);
            for (a, d) in f.dirs.iter().enumerate() {
                let mut ga = 0.0;
                let mut ht = 0.0;
                for &(b, i, j, v) in d {
                    let w = if i == j { 1.0 } else { 2.0 };
                    ga -= v * w * z[b][(i, j)];
                    ht -= v * w * z2[b][(i, j)];
                }
                g[a] = ga + tc[a] / slack;
                h[(a, k)] = ht;
                h[(k, a)] = ht;
            }
            g[k] = -eta + z.iter().map(|m| m.trace()).sum::<f64>();
            h[(k, k)] = z2.iter().map(|m| m.trace()).sum::<f64>();
            for a in 0..k {
                for c in a..k {
                    let mut acc = 0.0;
                    for &(b, i, j, v) in &f.dirs[a] {
                        for &(b2, p, q, w) in &f.dirs[c] {
                            if b != b2 {
                                continue;
                            }
                            let zb = &z[b];
                            for (ia, ja, ca) in pairs(i, j) {
                                if ca == 0.0 {
                                    continue;
                                }
                                for (pc, qc, cc) in pairs(p, q) {
                                    if cc == 0.0 {
                                        continue;
                                    }
                                    // tr(Z e_ia e_jaᵀ Z e_pc e_qcᵀ) = Z[qc, ia] Z[ja, pc]
                                    acc += v * w * ca * cc * zb[(qc, ia)] * zb[(ja, pc)];
                                }
                            }
                        }
                    }
                    acc += tc[a] * tc[c] / (slack * slack);
                    h[(a, c)] = acc;
                    h[(c, a)] = acc;
                }
            }
            // Newton step.
            let gv = nalgebra::DVector::from_vec(g.clone());
            let mut hr = h.clone();
            for i in 0..nvar {
                hr[(i, i)] += 1e-12 * (1.0 + h[(i, i)].abs());
            }
            let step = match hr.clone().cholesky() {
                Some(ch) => ch.solve(&(-&gv)),
                None => match hr.lu().solve(&(-&gv)) {
                    Some(s) => s,
                    None => break,
                },
            };
            let dec = -gv.dot(&step);
            if !dec.is_finite() || dec < 1e-9 {
                break;
            }
            let cur = match phi(&y, t, eta) {
                Some(c) => c,
                None => break,
            };
            let mut alpha = 1.0;
            let mut moved = false;
            for _ in 0..60 {
                let ny: Vec<f64> = (0..k).map(|i| y[i] + alpha * step[i]).collect();
                let nt = t + alpha * step[k];
                if let Some(v) = phi(&ny, nt, eta) {
                    if v <= cur - 0.25 * alpha * dec {
                        y = ny;
                        t = nt;
                        moved = true;
                        break;
                    }
                }
                alpha *= 0.5;
            }
            if !moved || dec < 1e-7 {
                break;
            }
        }
        // On the central path, the largest margin is at most `t + (m + 1) / η`.
        let gap = (m_total as f64 + 2.0) / eta;
        // A positive margin, or a margin that converges to zero (a face of the cone: the
        // caller rounds onto it exactly), is offered.
        let near = gap < 1e-5 * scale && t > -1e-6 * scale;
        if (t > 0.0 || near) && accept(&y, t) {
            return Margin {
                y,
                t,
                infeasible: false,
            };
        }
        if t + gap < -1e-9 * scale {
            return Margin {
                y,
                t,
                infeasible: true,
            };
        }
        if gap < 1e-10 * scale {
            break;
        }
        eta *= 6.0;
    }
    Margin {
        y,
        t,
        infeasible: t <= 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_a_positive_margin_for_a_feasible_family() {
        // [[1, y], [y, 1 - y]] is positive definite for small y.
        let f = Family {
            g0: vec![DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 1.0])],
            dirs: vec![vec![(0, 0, 1, 1.0), (0, 1, 1, -1.0)]],
        };
        let m = maximise_margin(&f, |_, t| t > 0.3, &|| false);
        assert!(m.t > 0.3, "{m:?}");
        assert!(!m.infeasible);
    }

    #[test]
    fn reports_an_infeasible_family() {
        // [[-1, y], [y, 1]]: the first diagonal entry is always -1.
        let f = Family {
            g0: vec![DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 0.0, 1.0])],
            dirs: vec![vec![(0, 0, 1, 1.0)]],
        };
        let m = maximise_margin(&f, |_, _| true, &|| false);
        assert!(m.infeasible, "{m:?}");
        assert!(m.t < 0.0);
    }

    #[test]
    fn needs_the_direction_to_become_feasible() {
        // [[y - 2, 1], [1, 3 - y]]: feasible only around y = 2.5 (margin (1 ± …)).
        let f = Family {
            g0: vec![DMatrix::from_row_slice(2, 2, &[-2.0, 1.0, 1.0, 3.0])],
            dirs: vec![vec![(0, 0, 0, 1.0), (0, 1, 1, -1.0)]],
        };
        let m = maximise_margin(&f, |_, _| false, &|| false);
        assert!(m.t < 0.0 || m.y[0] > 2.0, "{m:?}");
        // The best margin is at y = 2.5: eigenvalues of [[0.5, 1], [1, 0.5]] are 1.5 and -0.5.
        assert!(m.infeasible);
    }
}
