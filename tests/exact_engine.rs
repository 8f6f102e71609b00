//! The exact engine and the quaternion algebra over the exact scalar `Ex`: algebraic laws on
//! random rationals and random rational rotations, symbolic identities decided by normal forms
//! (and their false variants decided false), radical identities, exact half-turn extraction,
//! and the agreement of `f64` with the exact values.

use num_bigint::BigInt;
use num_rational::BigRational;
use proptest::prelude::*;
use quatlab::check::{check_source, Verdict};
use quatlab::exact::coeff::Q;
use quatlab::exact::ex::Ex;
use quatlab::geom::{
    matrix, quat_from_matrix, quat_from_matrix_robust, rot_x, GeomError, Mat, Quat, Vec3,
};
use quatlab::scalar::Scalar;

fn ex(n: i64, d: i64) -> Ex {
    Ex::rational(Q::ratio(n, d))
}

fn rat() -> impl Strategy<Value = Ex> {
    (-30i64..=30, 1i64..=12).prop_map(|(n, d)| ex(n, d))
}

fn quat() -> impl Strategy<Value = Quat<Ex>> {
    (rat(), rat(), rat(), rat()).prop_map(|(x, y, z, w)| Quat::new(x, y, z, w))
}

/// A rational point of S³ by inverse stereographic projection of (a, b, c) ∈ ℚ³.
fn unit_quat() -> impl Strategy<Value = Quat<Ex>> {
    (rat(), rat(), rat(), any::<bool>()).prop_map(|(a, b, c, flip)| {
        let s = a.clone() * a.clone() + b.clone() * b.clone() + c.clone() * c.clone();
        let d = Ex::one() + s.clone();
        let two = Ex::from_int(2);
        let q = Quat::new(
            (two.clone() * a).div(d.clone()),
            (two.clone() * b).div(d.clone()),
            (two * c).div(d.clone()),
            (Ex::one() - s).div(d),
        );
        // Half turns (q_w = 0) are reached when |(a, b, c)| = 1; `flip` also tries the
        // point with w and x exchanged, so both kinds of branch are exercised.
        if flip {
            Quat::new(q.w.clone(), q.y.clone(), q.z.clone(), q.x.clone())
        } else {
            q
        }
    })
}

fn half_turn() -> impl Strategy<Value = Quat<Ex>> {
    // (x, y, z, 0) with x² + y² + z² = 1: the stereographic image of a point of S² at w = 0.
    (rat(), rat()).prop_map(|(a, b)| {
        let s = a.clone() * a.clone() + b.clone() * b.clone();
        let d = Ex::one() + s.clone();
        let two = Ex::from_int(2);
        Quat::new(
            (two.clone() * a).div(d.clone()),
            (two * b).div(d.clone()),
            (Ex::one() - s).div(d),
            Ex::zero(),
        )
    })
}

fn same(a: &Quat<Ex>, b: &Quat<Ex>) -> bool {
    a == b
}

fn same_up_to_sign(a: &Quat<Ex>, b: &Quat<Ex>) -> bool {
    a == b || *a == -b.clone()
}

fn mat_eq(a: &Mat<Ex>, b: &Mat<Ex>) -> bool {
    a.shape() == b.shape()
        && a.entries()
            .iter()
            .zip(b.entries())
            .all(|(x, y)| (x.clone() - y.clone()).zero_status() == Some(true))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, .. ProptestConfig::default() })]

    #[test]
    fn hamilton_product_is_associative(p in quat(), q in quat(), r in quat()) {
        prop_assert!(same(&((p.clone() * q.clone()) * r.clone()), &(p * (q * r))));
    }

    #[test]
    fn conjugate_reverses_products_and_is_an_involution(p in quat(), q in quat()) {
        prop_assert!(same(&(p.clone() * q.clone()).conj(), &(q.conj() * p.conj())));
        prop_assert!(same(&p.conj().conj(), &p));
    }

    #[test]
    fn the_norm_is_multiplicative(p in quat(), q in quat()) {
        prop_assert_eq!((p.clone() * q.clone()).norm2(), p.norm2() * q.norm2());
    }

    #[test]
    fn q_and_minus_q_give_the_same_matrix(q in unit_quat()) {
        prop_assert!(mat_eq(&matrix(&q), &matrix(&-q.clone())));
    }

    #[test]
    fn matrix_is_a_homomorphism(p in unit_quat(), q in unit_quat()) {
        let lhs = matrix(&(p.clone() * q.clone()));
        let rhs = matrix(&p).mul(&matrix(&q)).expect("3×3 times 3×3");
        prop_assert!(mat_eq(&lhs, &rhs));
    }

    #[test]
    fn matrix_rotates_like_q_p_q_star(q in unit_quat(), x in rat(), y in rat(), z in rat()) {
        let v = Vec3::new(x, y, z);
        let by_matrix = matrix(&q).mul_vec3(&v).expect("3×3 times a vector");
        let by_quat = (q.clone() * Quat::from_vector(v) * q.conj()).vector();
        prop_assert_eq!(by_matrix, by_quat);
    }

    #[test]
    fn robust_extraction_inverts_matrix_up_to_sign(q in unit_quat()) {
        let back = quat_from_matrix_robust(&matrix(&q)).expect("a numeric matrix decides its branch");
        prop_assert!(same_up_to_sign(&back, &q), "{back:?} vs {q:?}");
    }

    #[test]
    fn robust_extraction_handles_every_half_turn(q in half_turn()) {
        let back = quat_from_matrix_robust(&matrix(&q)).expect("branch decided");
        prop_assert!(same_up_to_sign(&back, &q));
    }

    #[test]
    fn the_lecture_extraction_needs_q_w_nonzero(q in unit_quat()) {
        match quat_from_matrix(&matrix(&q)) {
            Ok(e) => {
                prop_assert!(q.w.zero_status() == Some(false));
                prop_assert!(same_up_to_sign(&e.q, &q));
                prop_assert!(e.side_condition.zero_status() == Some(false));
            }
            Err(GeomError::HalfTurn) => prop_assert!(q.w.zero_status() == Some(true)),
            Err(other) => prop_assert!(false, "unexpected {other:?}"),
        }
    }

    #[test]
    fn the_lecture_extraction_reports_half_turns(q in half_turn()) {
        prop_assert_eq!(quat_from_matrix(&matrix(&q)).map(|e| e.q), Err(GeomError::HalfTurn));
    }

    /// The f64 Hamilton product is within 7u‖p‖‖q‖ of the exact product, componentwise
    /// (u = 2⁻⁵³; each component is a sum of four products, γ₆ < 7u), where the exact value is
    /// rounded correctly by `Ex::to_f64`.
    #[test]
    fn f64_agrees_with_exact_within_the_stated_bound(p in quat(), q in quat()) {
        let exact = p.clone() * q.clone();
        let f = p.map(|x| x.to_f64()) * q.map(|x| x.to_f64());
        let u = f64::EPSILON / 2.0;
        let bound = 7.0 * u * p.norm2().to_f64().sqrt() * q.norm2().to_f64().sqrt();
        for (a, b) in exact.to_array().iter().zip(f.to_array()) {
            prop_assert!((a.to_f64() - b).abs() <= bound + f64::MIN_POSITIVE, "{} vs {}", a.to_f64(), b);
        }
    }
}

fn verdicts(src: &str) -> Vec<Verdict> {
    let t = check_source("t.proof", src);
    assert!(t.syntax_errors.is_empty(), "{:?}", t.syntax_errors);
    t.steps().map(|s| s.verdict).collect()
}

#[test]
fn symbolic_identities_hold_and_false_variants_fail() {
    let hamilton = "quaternion p, q\nclaim p q = (p_x q_w + p_y q_z - p_z q_y + p_w q_x) i + (-p_x q_z + p_y q_w + p_z q_x + p_w q_y) j + (p_x q_y - p_y q_x + p_z q_w + p_w q_z) k + (-p_x q_x - p_y q_y - p_z q_z + p_w q_w)\n";
    assert_eq!(verdicts(hamilton), [Verdict::Verified]);
    assert_eq!(
        verdicts(&hamilton.replace("+ p_y q_z", "- p_y q_z")),
        [Verdict::Refuted]
    );

    let rodrigues = "quaternion p, q\nvector u\nangle θ\nassume p_w = 0\nassume |u| = 1\nassume q = axis_angle(u, θ)\nclaim q p q* = ((1 - cos θ)(u · p_v) u + cos θ p_v + sin θ (u × p_v), 0)\n";
    assert_eq!(verdicts(rodrigues), [Verdict::Verified]);
    assert_eq!(
        verdicts(&rodrigues.replace("+ sin θ", "- sin θ")),
        [Verdict::Refuted]
    );
    assert_eq!(
        verdicts(&rodrigues.replace("assume |u| = 1\n", "")),
        [Verdict::Refuted],
        "the unit constraint is needed"
    );

    let trace = "quaternion q\nassume |q| = 1\nclaim trace(homogeneous(matrix(q))) = 4 q_w²\nclaim matrix(q)[2, 1] - matrix(q)[1, 2] = 4 q_w q_z\n";
    assert_eq!(verdicts(trace), [Verdict::Verified, Verdict::Verified]);
    assert_eq!(
        verdicts(&trace.replace("homogeneous(matrix(q))", "matrix(q)")),
        [Verdict::Refuted, Verdict::Verified]
    );
    assert_eq!(
        verdicts(&trace.replace("= 4 q_w q_z", "= 4 q_w q_x")),
        [Verdict::Verified, Verdict::Refuted]
    );
    assert_eq!(
        verdicts(&trace.replace("assume |q| = 1\n", "")),
        [Verdict::Refuted, Verdict::Verified]
    );
}

#[test]
fn half_and_double_angle_formulas_are_normal_form_identities() {
    let src = "angle θ, α, γ\nclaim sin²(θ/2) = (1 - cos θ)/2\nclaim 2 sin(θ/2) cos(θ/2) = sin θ\nclaim cos(2θ) = cos²θ - sin²θ\nclaim sin(α + γ) = sin α cos γ + cos α sin γ\nclaim cos(θ + 2π) = cos θ\nclaim sin(θ/2 + π) = -sin(θ/2)\nclaim sqrt(1 - cos²(θ/2)) ~ sin(θ/2)\nclaim sqrt(1 - cos²(θ/2)) = sin(θ/2)\n";
    let v = verdicts(src);
    assert_eq!(&v[..7], &[Verdict::Verified; 7]);
    assert_eq!(
        v[7],
        Verdict::Refuted,
        "the principal root is |sin(θ/2)|, which differs from sin(θ/2) where that is negative"
    );
}

#[test]
fn radical_identities() {
    let src = "claim sqrt(8) = 2 √2\nclaim √2 √3 = √6\nclaim sqrt(3 + 2√2) = 1 + √2\nclaim sqrt(2 + √3) = (√6 + √2)/2\nclaim sqrt(2 - √2) = √2/sqrt(2 + √2)\nclaim cos(15°) = (√6 + √2)/4\nclaim cos(22.5°) = sqrt(2 + √2)/2\nclaim sin(7.5°) ≠ 0\nclaim sqrt(2) ≠ 1.4142\n";
    assert_eq!(verdicts(src), vec![Verdict::Verified; 9]);
    let t = check_source("t.proof", "show sqrt(2 + √2)\nshow sqrt(2 - √2)\n");
    let shown: Vec<String> = t
        .items
        .iter()
        .filter_map(|i| match i {
            quatlab::check::Item::Show(s) => Some(s.exact.clone()),
            _ => None,
        })
        .collect();
    assert_eq!(shown.len(), 2);
    assert!(shown[0].contains("√(2 + √2)"), "{shown:?}");
    // Displayed as a root again, though it is computed inside ℚ(√2, √(2 + √2)) (see the
    // unit test `nested_radical_found_in_tower` for the generator count).
    assert_eq!(shown[1], "√(2 - √2)");
}

#[test]
fn exact_half_turn_extraction_is_not_the_zero_quaternion() {
    // R_x(180°) = diag(1, -1, -1).
    let m = rot_x(Ex::from_int(-1), Ex::zero());
    let q = quat_from_matrix_robust(&m).expect("decided");
    assert!(
        same_up_to_sign(
            &q,
            &Quat::new(Ex::one(), Ex::zero(), Ex::zero(), Ex::zero())
        ),
        "{q:?}"
    );
    assert!(matches!(quat_from_matrix(&m), Err(GeomError::HalfTurn)));
    let t = check_source("t.proof", "claim quat_from_matrix_robust(R_x(180°)) ~ (1, 0, 0, 0)\nclaim quat_from_matrix(R_x(180°)) ~ (1, 0, 0, 0)\n");
    let v: Vec<Verdict> = t.steps().map(|s| s.verdict).collect();
    assert_eq!(v, [Verdict::Verified, Verdict::Error]);
    assert!(t
        .steps()
        .nth(1)
        .is_some_and(|s| s.message.contains("q_w ≠ 0")));
}

#[test]
fn failures_are_values_not_panics() {
    let z = Ex::from_int(3).div(Ex::zero());
    assert!(z.err().is_some());
    let v = verdicts("claim cos(1) = 1\nclaim sin(1) = 0\nscalar a\nclaim 1/(a - a) = 0\nclaim a^60 a^60 a^60 = a^180\n");
    assert_eq!(
        v,
        [
            Verdict::Error,
            Verdict::Error,
            Verdict::Error,
            Verdict::Error
        ]
    );
}

#[test]
fn exact_values_round_to_f64_correctly() {
    let two = Ex::from_int(2).sqrt();
    assert_eq!(two.to_f64(), std::f64::consts::SQRT_2);
    let third = Ex::from_rational(&BigRational::new(BigInt::from(1), BigInt::from(3)));
    assert_eq!(third.to_f64(), 1.0 / 3.0);
}

#[test]
fn special_angles_pi_over_n_and_their_halvings_are_exact() {
    // π/n is a multiple of 3° (or a halving of one) for these n.
    let mut src = String::new();
    let ns = [1, 2, 3, 4, 5, 6, 8, 10, 12, 15, 16, 20, 24, 30, 40, 60, 120];
    for n in ns {
        src.push_str(&format!(
            "claim cos(π/{n})² + sin(π/{n})² = 1\nshow cos(π/{n})\n"
        ));
    }
    let t = check_source("t.proof", &src);
    assert!(
        t.steps().all(|s| s.verdict == Verdict::Verified),
        "{}",
        quatlab::render::text_file(&t)
    );
    let shows: Vec<(String, String)> = t
        .items
        .iter()
        .filter_map(|i| match i {
            quatlab::check::Item::Show(s) => Some((
                s.float.clone().unwrap_or_default(),
                s.float_error.clone().unwrap_or_default(),
            )),
            _ => None,
        })
        .collect();
    assert_eq!(shows.len(), ns.len());
    for (n, (f, err)) in ns.iter().zip(&shows) {
        let expect = (std::f64::consts::PI / *n as f64).cos();
        let got: f64 = f.parse().unwrap_or(f64::NAN);
        assert!((got - expect).abs() < 1e-6, "π/{n}: {f}");
        assert!(
            err == "0" || err.ends_with("e-16") || err.ends_with("e-17"),
            "π/{n}: f64 - exact = {err}"
        );
    }
    // π/7 is not constructible, but it is exact in the field of cos(2π/14): decided.
    assert_eq!(
        verdicts("claim cos(π/7) = 0\nclaim cos(π/7) + cos(3π/7) + cos(5π/7) = 1/2\n"),
        [Verdict::Refuted, Verdict::Verified],
    );
}

#[test]
fn many_radicals_never_make_an_identity_false() {
    // Eleven independent square roots, then √2 √3 against √6: the tower search may give up
    // (an error), but it must never decide the identity wrongly.
    let src = "show √5 + √7 + √11 + √13 + √17 + √19 + √23 + √29 + √31 + √37 + √41\nclaim √2 √3 ≠ √6\nclaim √2 √3 = √6\n";
    let t = check_source("t.proof", src);
    let v: Vec<Verdict> = t.steps().map(|s| s.verdict).collect();
    assert!(
        v[0] != Verdict::Verified,
        "{}",
        quatlab::render::text_file(&t)
    );
    assert!(
        v[1] != Verdict::Refuted,
        "{}",
        quatlab::render::text_file(&t)
    );
}

#[test]
fn a_byte_order_mark_is_not_text() {
    let t = check_source("t.proof", "\u{feff}quaternion p, q\nclaim (p q)* = q* p*\n");
    assert!(t.syntax_errors.is_empty());
    assert_eq!(
        t.steps().map(|s| s.verdict).collect::<Vec<_>>(),
        [Verdict::Verified]
    );
}

/// `Poly::substitute` at numbers: the value summed in ℚ is the value computed by hand, the
/// same as substituting one variable at a time (numbers beside kept variables), and the same
/// as going through an image that is a polynomial.
#[test]
fn substituting_numbers_gives_the_polynomials_value() {
    use quatlab::exact::poly::Poly;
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
