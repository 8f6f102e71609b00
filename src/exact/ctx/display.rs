//! Display of normal forms in radical form: symbol and radical names, merged integer radicals,
//! the cyclotomic basis `1, cos θ, cos 2θ, …`, abbreviated huge values.

use super::*;

impl Ctx {
    /// A number shown over the common denominator of its (displayed) coefficients, as
    /// `(√6 + √2)/4`; a single term or integer coefficients are shown as they are.
    pub fn display_over_denominator(&self, p: &Poly) -> String {
        let d = self.data.borrow();
        let terms = match d.fixed {
            Some(cs) if p.contains(cs.0) || p.contains(cs.1) => display_terms_fixed(&d.gens, cs, p),
            _ => display_terms_cyclo(&d.gens, d.cyclo.as_ref(), p),
        };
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
        if let Some(cs) = d.fixed.filter(|cs| p.contains(cs.0) || p.contains(cs.1)) {
            return format_terms(&display_terms_fixed(&d.gens, cs, p)) + &elided(p);
        }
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
    cyc: Option<&(Var, u64, std::rc::Rc<UPoly>)>,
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
    let mut groups: Vec<(Vec<(Var, u32)>, UPoly)> = Vec::new();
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
                let b = upoly::to_chebyshev(u);
                let nb: UPoly = b.iter().map(|x| x.neg()).collect();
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
        for (j, b) in upoly::to_chebyshev(&u).into_iter().enumerate() {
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

/// `p` (power basis in `c`) in the basis `U_0, U_1, …` of the Chebyshev polynomials of the
/// second kind (`s U_{k-1}(c) = sin kγ`), by `c U_k = (U_{k+1} + U_{k-1})/2`.
pub(super) fn to_chebyshev_u(p: &[Q]) -> UPoly {
    let mut out: UPoly = Vec::new();
    let mut pow: UPoly = vec![Q::ONE];
    let half = Q::ratio(1, 2);
    for (e, a) in p.iter().enumerate() {
        if e > 0 {
            let mut next = vec![Q::ZERO; pow.len() + 1];
            for (k, b) in pow.iter().enumerate() {
                let h = b.mul(&half);
                next[k + 1] = next[k + 1].add(&h);
                if k > 0 {
                    next[k - 1] = next[k - 1].add(&h);
                }
            }
            pow = next;
        }
        if !a.is_zero() {
            let n = out.len().max(pow.len());
            out.resize(n, Q::ZERO);
            for (k, b) in pow.iter().enumerate() {
                out[k] = out[k].add(&b.mul(a));
            }
        }
    }
    upoly::trim(out)
}

/// The terms of `p` as shown, with the powers of the fixed base angle's `c = cos γ` and
/// `s = sin γ` rewritten in the basis `1, cos γ, cos 2γ, …, sin γ, sin 2γ, …` (so
/// `2 c s` is shown as `sin(2γ)`); `cs` are the two generators.
fn display_terms_fixed(gens: &[Gen], cs: (Var, Var), p: &Poly) -> Vec<(Q, String)> {
    let (cv, sv) = cs;
    let gamma = match gens.get(cv as usize).map(|g| &g.kind) {
        Some(GenKind::FixedCos { j, m, .. }) => {
            num_rational::BigRational::new(BigInt::from(360 * *j), BigInt::from(*m))
        }
        _ => return display_terms(gens, p),
    };
    // Group the terms by the rest of their monomial and the power of s (0 or 1).
    let mut groups: Vec<(crate::exact::poly::VarPowers, u32, UPoly)> = Vec::new();
    for t in p.terms().take(MAX_SHOWN_TERMS) {
        let e = t.exp(cv) as usize;
        let es = t.exp(sv);
        if es > 1 {
            return display_terms(gens, p);
        }
        let rest: Vec<(Var, u32)> = t
            .vars()
            .into_iter()
            .filter(|(v, _)| *v != cv && *v != sv)
            .collect();
        let idx = match groups.iter().position(|(r, k, _)| *r == rest && *k == es) {
            Some(i) => i,
            None => {
                groups.push((rest, es, Vec::new()));
                groups.len() - 1
            }
        };
        let u = &mut groups[idx].2;
        if u.len() <= e {
            u.resize(e + 1, Q::ZERO);
        }
        u[e] = u[e].add(t.coeff);
    }
    // The constant rest first, the cosines before the sines.
    groups.sort_by_key(|(r, k, _)| (!r.is_empty(), *k));
    let mut out = Vec::new();
    for (rest, es, u) in groups {
        let (rc, rbody) = match Poly::monomial(Q::ONE, &rest) {
            Ok(m) if !rest.is_empty() => display_terms(gens, &m)
                .into_iter()
                .next()
                .unwrap_or((Q::ONE, String::new())),
            _ => (Q::ONE, String::new()),
        };
        let basis = if es == 0 {
            upoly::to_chebyshev(&u)
        } else {
            to_chebyshev_u(&u)
        };
        for (j, b) in basis.into_iter().enumerate() {
            if b.is_zero() {
                continue;
            }
            let mut body = Vec::new();
            if es == 0 && j > 0 {
                body.push(format!("cos({})", show_turn(&gamma, j as i64)));
            }
            if es == 1 {
                body.push(format!("sin({})", show_turn(&gamma, j as i64 + 1)));
            }
            if !rbody.is_empty() {
                body.push(rbody.clone());
            }
            out.push((b.mul(&rc), body.join(" ")));
        }
    }
    out
}

/// The display name of an angle base generator: `cos θ`, `sin(θ/2)`, `cos(t·θ)`.
pub fn base_name(f: &str, angle: &str, den: u32) -> String {
    if den == 1 && angle.contains('·') {
        format!("{f}({angle})")
    } else if den == 1 {
        format!("{f} {angle}")
    } else {
        format!("{f}({angle}/{den})")
    }
}

pub(super) fn subscript(n: usize) -> String {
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
    let mut order: Vec<crate::exact::poly::Term<'_>> =
        p.terms().filter(|t| t.is_constant()).collect();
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

pub(super) fn format_terms(terms: &[(Q, String)]) -> String {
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
}
