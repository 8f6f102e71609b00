//! Slips built from true identities: each case takes an identity that holds (a rotation's
//! sandwich `q p q*`, the entries of `matrix(q)`, `R_x`/`R_y`/`R_z` written out, a sum with two
//! equal terms, an associative product), injects one slip (the conjugate dropped, the
//! conjugate on the wrong factor, one side transposed, the sign of one of two equal terms
//! flipped, two factors swapped), checks the file and asserts that the FIRST hint names that
//! slip, on the side it is on, and that its rewritten step holds when it is checked again.
//! Run with `--nocapture` for the number of cases of each kind.

use quatlab::check::{check_source, HintKind, Side, SignSlip, StepTrace, Verdict};
use std::collections::BTreeMap;

/// One generated case: the file's declarations, the slipped claim, and the slip it is.
struct Case {
    prelude: String,
    claim: String,
    slip: Slip,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Slip {
    MissingConjugate,
    ConjugateSide,
    /// The side written in the row-vector convention.
    Transpose(Side),
    /// The sign of one of two equal terms: the rank of the flipped one among the terms written
    /// the same way after the flip, and the side.
    Sign(usize, Side),
    ProductOrder(Side),
}

impl Slip {
    fn name(self) -> &'static str {
        match self {
            Slip::MissingConjugate => "missing conjugate",
            Slip::ConjugateSide => "conjugate on the wrong side",
            Slip::Transpose(_) => "a side transposed",
            Slip::Sign(..) => "the sign of one of two equal terms",
            Slip::ProductOrder(_) => "factors swapped",
        }
    }
}

/// The only step of `src`'s one claim.
fn the_step(src: &str) -> StepTrace {
    let t = check_source("slip.proof", src);
    let steps: Vec<&StepTrace> = t.steps().collect();
    assert_eq!(steps.len(), 1, "{src}");
    steps[0].clone()
}

fn sandwiches(out: &mut Vec<Case>) {
    let axes = [
        "[1, 0, 0]",
        "[0, 1, 0]",
        "[0, 0, 1]",
        "[0, 3/5, 4/5]",
        "[2/3, 2/3, 1/3]",
    ];
    let angles = ["60°", "90°", "120°", "45°"];
    let vectors = [[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 2, 3], [2, -1, 1]];
    for axis in axes {
        for angle in angles {
            for v in vectors {
                let prelude = format!("let c = axis_angle({axis}, {angle})\n");
                let p = format!("({}, {}, {}, 0)", v[0], v[1], v[2]);
                let rhs = format!("(matrix(c) [{}, {}, {}], 0)", v[0], v[1], v[2]);
                out.push(Case {
                    prelude: prelude.clone(),
                    claim: format!("c {p} c = {rhs}"),
                    slip: Slip::MissingConjugate,
                });
                out.push(Case {
                    prelude: prelude.clone(),
                    claim: format!("{rhs} = c* {p} c"),
                    slip: Slip::ConjugateSide,
                });
                out.push(Case {
                    prelude,
                    claim: format!("c⁻¹ {p} c = {rhs}"),
                    slip: Slip::ConjugateSide,
                });
            }
        }
    }
    // And symbolically, for every unit q and pure p.
    let prelude = "quaternion q, p\nassume |q| = 1\nassume p_w = 0\n".to_string();
    for (claim, slip) in [
        ("q p q = (matrix(q) p_v, 0)", Slip::MissingConjugate),
        ("(matrix(q) p_v, 0) = q p q", Slip::MissingConjugate),
        ("q* p q = (matrix(q) p_v, 0)", Slip::ConjugateSide),
        ("(matrix(q) p_v, 0) = inverse(q) p q", Slip::ConjugateSide),
    ] {
        out.push(Case {
            prelude: prelude.clone(),
            claim: claim.to_string(),
            slip,
        });
    }
}

/// `R_x`, `R_y`, `R_z` written out in the row-vector convention (the transpose), on either
/// side of the builtin.
fn transposes(out: &mut Vec<Case>) {
    // Not 120°: there twice the angle is the negated angle (240° = -120°), so "the half angle
    // taken twice" is as true as the transpose and, being tried first, is the first hint.
    let angles = ["θ", "2θ", "30°", "45°", "60°", "72°", "100°", "150°"];
    for axis in ["x", "y", "z"] {
        for a in angles {
            let (c, s) = (format!("cos({a})"), format!("sin({a})"));
            // The transpose of the column-vector matrix: the sines change places.
            let m = match axis {
                "x" => format!("[[1, 0, 0], [0, {c}, {s}], [0, -{s}, {c}]]"),
                "y" => format!("[[{c}, 0, -{s}], [0, 1, 0], [{s}, 0, {c}]]"),
                _ => format!("[[{c}, {s}, 0], [-{s}, {c}, 0], [0, 0, 1]]"),
            };
            let r = format!("R_{axis}({a})");
            let prelude = "angle θ\n".to_string();
            out.push(Case {
                prelude: prelude.clone(),
                claim: format!("{m} = {r}"),
                slip: Slip::Transpose(Side::Left),
            });
            out.push(Case {
                prelude,
                claim: format!("{r} = {m}"),
                slip: Slip::Transpose(Side::Right),
            });
        }
    }
}

/// The lecture's `matrix(q)` written out, with the sign of one `q_w` term flipped: each such
/// term is written twice (in the entries `(i, j)` and `(j, i)`, with opposite signs), so after
/// the flip the two are written alike and the hint must say which one is wrong.
fn matrix_signs(out: &mut Vec<Case>) {
    // (entry, the term, its sign in the formula)
    let entries: [[&str; 3]; 3] = [
        [
            "1 - 2(q_y² + q_z²)",
            "2(q_x q_y - q_w q_z)",
            "2(q_x q_z + q_w q_y)",
        ],
        [
            "2(q_x q_y + q_w q_z)",
            "1 - 2(q_x² + q_z²)",
            "2(q_y q_z - q_w q_x)",
        ],
        [
            "2(q_x q_z - q_w q_y)",
            "2(q_y q_z + q_w q_x)",
            "1 - 2(q_x² + q_y²)",
        ],
    ];
    let flip = |e: &str| {
        if e.contains(" - q_w") {
            e.replace(" - q_w", " + q_w")
        } else {
            e.replace(" + q_w", " - q_w")
        }
    };
    for (i, j) in [(0, 1), (1, 0), (0, 2), (2, 0), (1, 2), (2, 1)] {
        let mut m = entries.map(|r| r.map(str::to_string));
        m[i][j] = flip(&m[i][j]);
        let text = format!(
            "[{}]",
            m.iter()
                .map(|r| format!("[{}]", r.join(", ")))
                .collect::<Vec<_>>()
                .join(", ")
        );
        // The flipped entry is the first of the pair in reading order when it is above the
        // diagonal.
        let nth = if i < j { 1 } else { 2 };
        for with_let in [false, true] {
            for on_left in [true, false] {
                let mut prelude = "quaternion q\nassume |q| = 1\n".to_string();
                let side = if with_let {
                    prelude.push_str(&format!("let M = {text}\n"));
                    "M".to_string()
                } else {
                    text.clone()
                };
                let (claim, s) = if on_left {
                    (format!("{side} = matrix(q)"), Side::Left)
                } else {
                    (format!("matrix(q) = {side}"), Side::Right)
                };
                out.push(Case {
                    prelude,
                    claim,
                    slip: Slip::Sign(nth, s),
                });
            }
        }
    }
}

/// `(a + b)² - (a - b)² = 4 k a b` written out, `k a² + 2k a b + … - (… - 2k a b …)`, with the
/// second `2k a b` given the wrong sign: the two equal terms are then written alike.
fn sum_signs(out: &mut Vec<Case>) {
    let pairs = [("x", "y"), ("u_x", "u_y"), ("q_w", "q_z"), ("y", "x")];
    for (a, b) in pairs {
        for k in 1..=8 {
            let prelude = "scalar x, y\nvector u\nquaternion q\n".to_string();
            let t = format!("{} {a} {b}", 2 * k);
            let sq = |v: &str| format!("{k} {v}²");
            let claim = format!(
                "{} + {t} + {} - ({} + {t} + {}) = {} {a} {b}",
                sq(a),
                sq(b),
                sq(a),
                sq(b),
                4 * k
            );
            out.push(Case {
                prelude,
                claim,
                slip: Slip::Sign(2, Side::Left),
            });
        }
    }
    // The same slip in the right side of a claim whose left side is the product.
    for k in 1..=8 {
        let prelude = "scalar x, y\n".to_string();
        let t = format!("{} x y", 2 * k);
        let claim = format!(
            "{} x y = {k} x² + {t} + {k} y² - ({k} x² + {t} + {k} y²)",
            4 * k
        );
        out.push(Case {
            prelude,
            claim,
            slip: Slip::Sign(2, Side::Right),
        });
    }
}

/// Associativity and the conjugate of a product, with two factors swapped on the right side.
fn products(out: &mut Vec<Case>) {
    // A small deterministic generator of quaternions with entries in -3..=3.
    let mut seed: u64 = 0x2545_f491_4f6c_dd1d;
    let mut next = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed % 7) as i64 - 3
    };
    let mut quat = || format!("({}, {}, {}, {})", next(), next(), next(), next() + 4);
    for _ in 0..20 {
        let (p, q, r) = (quat(), quat(), quat());
        out.push(Case {
            prelude: String::new(),
            claim: format!("({p} {q}) {r} = {p} ({r} {q})"),
            slip: Slip::ProductOrder(Side::Right),
        });
        out.push(Case {
            prelude: String::new(),
            claim: format!("({p} {q})* = {p}* {q}*"),
            slip: Slip::ProductOrder(Side::Right),
        });
    }
    // The units' products swapped: the right side conjugated or negated holds as well
    // (`k* = -k`), but the first hint is the order of the factors.
    for claim in ["j i = k", "k j = i", "i k = j"] {
        out.push(Case {
            prelude: String::new(),
            claim: claim.to_string(),
            slip: Slip::ProductOrder(Side::Left),
        });
    }
    let prelude = "quaternion a, b, c\n".to_string();
    for claim in ["(a b)* = a* b*", "(a b) c = a (c b)", "(a b) c = (b a) c"] {
        out.push(Case {
            prelude: prelude.clone(),
            claim: claim.to_string(),
            slip: Slip::ProductOrder(Side::Right),
        });
    }
}

/// Whether the first hint is the slip.
fn first_hint_is(kind: &HintKind, slip: Slip) -> bool {
    match (slip, kind) {
        (Slip::MissingConjugate, HintKind::MissingConjugate { inverse, .. }) => !inverse,
        (Slip::ConjugateSide, HintKind::ConjugateSide { .. }) => true,
        (Slip::Transpose(s), HintKind::Transpose { blamed, .. }) => *blamed == Some(s),
        (
            Slip::Sign(nth, s),
            HintKind::Sign {
                side,
                place,
                written,
                ..
            },
        ) => {
            *side == s
                && *written != SignSlip::Negation
                && place.as_ref().is_some_and(|p| p.of == 2 && p.nth == nth)
        }
        (Slip::ProductOrder(s), HintKind::ProductOrder { side, .. }) => *side == s,
        _ => false,
    }
}

#[test]
fn the_first_hint_is_the_slip_that_was_made() {
    let mut cases = Vec::new();
    sandwiches(&mut cases);
    transposes(&mut cases);
    matrix_signs(&mut cases);
    sum_signs(&mut cases);
    products(&mut cases);
    let mut counts: BTreeMap<&str, (usize, usize)> = BTreeMap::new();
    let mut failures = Vec::new();
    for case in &cases {
        let src = format!("{}claim {}\n", case.prelude, case.claim);
        let step = the_step(&src);
        let entry = counts.entry(case.slip.name()).or_default();
        if step.verdict != Verdict::Refuted {
            // At special numbers a slip can leave the identity true (`c p c` with `p` along
            // the axis of a half turn); those are not slips and are only counted.
            assert_eq!(step.verdict, Verdict::Verified, "{src}");
            entry.1 += 1;
            continue;
        }
        entry.0 += 1;
        let Some(first) = step.hints.first() else {
            failures.push(format!("no hint for {:?}:\n{src}", case.slip));
            continue;
        };
        if !first_hint_is(&first.kind, case.slip) {
            failures.push(format!(
                "the first hint for {:?} is `{}`:\n{src}",
                case.slip,
                first.text()
            ));
            continue;
        }
        // The rewritten step holds, checked again from its source.
        let st = first.step();
        let assume = st
            .assume
            .map(|a| format!("assume {a}\n"))
            .unwrap_or_default();
        let again = format!("{}{assume}claim {} = {}\n", case.prelude, st.lhs, st.rhs);
        let checked = the_step(&again);
        if checked.verdict != Verdict::Verified {
            failures.push(format!(
                "the rewrite of {:?} does not hold ({:?}):\n{again}",
                case.slip, checked.verdict
            ));
        }
    }
    for (kind, (refuted, held)) in &counts {
        println!("{kind}: {refuted} slips checked, {held} left the identity true");
    }
    let total: usize = counts.values().map(|c| c.0).sum();
    println!("{total} slips in all");
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
    // Each kind has enough real slips to mean something.
    for (kind, (refuted, _)) in &counts {
        assert!(*refuted >= 20, "{kind}: only {refuted} cases");
    }
}
