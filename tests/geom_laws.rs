//! Laws of `quatlab::geom`, checked over `f64`, over a test-only exact rational scalar `Rat`,
//! and against nalgebra.
//!
//! The float-versus-exact properties state their bounds in units of the unit roundoff
//! `u = f64::EPSILON / 2 = 2⁻⁵³`, with `γ_n = n u / (1 - n u)` as in Higham, *Accuracy and
//! Stability of Numerical Algorithms*, §3. The inputs are exact rationals; the float side starts
//! from their correctly rounded `f64` images, so each input carries one rounding too.

use nalgebra::{Rotation3, Unit, UnitQuaternion, Vector3};
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{Signed, Zero};
use proptest::prelude::*;
use quatlab::exact::rational_to_f64;
use quatlab::geom::{
    axis_angle, axis_angle_from_quat, homogeneous, lerp, lerp_scalar, matrix, quat_from_matrix,
    quat_from_matrix_robust, robust_branches, robust_choice, rot_x, rot_y, rot_z, slerp,
    slerp_dyadic, slerp_f64, slerp_shortest, slerp_shortest_f64, Component, GeomError, Mat, Quat,
    Scal, Vec3,
};
use quatlab::scalar::Scalar;
use std::cmp::Ordering;
use std::ops::{Add, Mul, Neg, Sub};

// ---------------------------------------------------------------------------------------------
// A test-only exact scalar.
// ---------------------------------------------------------------------------------------------

/// An exact rational, or the error marker `None` (division by zero, the square root of a
/// rational that is not a perfect square), which propagates through arithmetic like NaN.
#[derive(Clone, Debug, PartialEq)]
struct Rat(Option<BigRational>);

impl Rat {
    fn int(n: i64) -> Rat {
        Rat(Some(BigRational::from_integer(BigInt::from(n))))
    }
    fn ratio(n: i64, d: i64) -> Rat {
        Rat::from_ratio(n, d)
    }
    fn value(&self) -> &BigRational {
        self.0
            .as_ref()
            .expect("an exact value, not the error marker")
    }
}

fn lift(a: Rat, b: Rat, f: impl FnOnce(BigRational, BigRational) -> BigRational) -> Rat {
    match (a.0, b.0) {
        (Some(x), Some(y)) => Rat(Some(f(x, y))),
        _ => Rat(None),
    }
}

impl Add for Rat {
    type Output = Rat;
    fn add(self, b: Rat) -> Rat {
        lift(self, b, |x, y| x + y)
    }
}
impl Sub for Rat {
    type Output = Rat;
    fn sub(self, b: Rat) -> Rat {
        lift(self, b, |x, y| x - y)
    }
}
impl Mul for Rat {
    type Output = Rat;
    fn mul(self, b: Rat) -> Rat {
        lift(self, b, |x, y| x * y)
    }
}
impl Neg for Rat {
    type Output = Rat;
    fn neg(self) -> Rat {
        Rat(self.0.map(|x| -x))
    }
}

/// The non-negative square root of a non-negative integer that is a perfect square.
fn int_sqrt(n: &BigInt) -> Option<BigInt> {
    if n.is_negative() {
        return None;
    }
    let r = n.sqrt();
    (&r * &r == *n).then_some(r)
}

impl Scalar for Rat {
    fn zero() -> Self {
        Rat::int(0)
    }
    fn one() -> Self {
        Rat::int(1)
    }
    fn from_int(n: i64) -> Self {
        Rat::int(n)
    }
    fn from_ratio(num: i64, den: i64) -> Self {
        if den == 0 {
            Rat(None)
        } else {
            Rat(Some(BigRational::new(BigInt::from(num), BigInt::from(den))))
        }
    }
    fn from_rational(q: &BigRational) -> Self {
        Rat(Some(q.clone()))
    }
    fn div(self, d: Self) -> Self {
        match (self.0, d.0) {
            (Some(x), Some(y)) if !y.is_zero() => Rat(Some(x / y)),
            _ => Rat(None),
        }
    }
    fn sqrt(self) -> Self {
        // A reduced fraction is a perfect square iff its numerator and denominator are.
        let root = self.0.and_then(|q| {
            let n = int_sqrt(q.numer())?;
            let d = int_sqrt(q.denom())?;
            Some(BigRational::new(n, d))
        });
        Rat(root)
    }
    fn zero_status(&self) -> Option<bool> {
        self.0.as_ref().map(Zero::is_zero)
    }
    fn compare(&self, other: &Self) -> Option<Ordering> {
        match (&self.0, &other.0) {
            (Some(a), Some(b)) => Some(a.cmp(b)),
            _ => None,
        }
    }
    fn to_f64(&self) -> f64 {
        self.0.as_ref().map_or(f64::NAN, rational_to_f64)
    }
}

// ---------------------------------------------------------------------------------------------
// Strategies and helpers.
// ---------------------------------------------------------------------------------------------

fn rat() -> impl Strategy<Value = Rat> {
    (-60i64..=60, 1i64..=24).prop_map(|(n, d)| Rat::ratio(n, d))
}

fn quat_rat() -> impl Strategy<Value = Quat<Rat>> {
    (rat(), rat(), rat(), rat()).prop_map(|(x, y, z, w)| Quat::new(x, y, z, w))
}

fn vec_rat() -> impl Strategy<Value = Vec3<Rat>> {
    (rat(), rat(), rat()).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

/// A rational point of S³ by inverse stereographic projection of `(a, b, c)`:
/// `(2a, 2b, 2c, 1 - a² - b² - c²) / (1 + a² + b² + c²)`, exactly of norm 1.
fn unit_from_point(a: Rat, b: Rat, c: Rat) -> Quat<Rat> {
    let s = a.square() + b.square() + c.square();
    let d = Rat::one() + s.clone();
    let f = |n: Rat| n.div(d.clone());
    Quat::new(
        f(a.scale(2)),
        f(b.scale(2)),
        f(c.scale(2)),
        f(Rat::one() - s),
    )
}

/// A rational half turn `(x, y, z, 0)`, from a rational point of S² by inverse stereographic
/// projection of `(a, b)`, with the axis components permuted by `perm`.
fn half_turn_from_point(a: Rat, b: Rat, perm: u8) -> Quat<Rat> {
    let s = a.square() + b.square();
    let d = Rat::one() + s.clone();
    let f = |n: Rat| n.div(d.clone());
    let (x, y, z) = (f(a.scale(2)), f(b.scale(2)), f(Rat::one() - s));
    let (x, y, z) = match perm % 3 {
        0 => (x, y, z),
        1 => (z, x, y),
        _ => (y, z, x),
    };
    Quat::new(x, y, z, Rat::zero())
}

fn unit_rat() -> impl Strategy<Value = Quat<Rat>> {
    prop_oneof![
        4 => (rat(), rat(), rat()).prop_map(|(a, b, c)| unit_from_point(a, b, c)),
        1 => (rat(), rat(), 0u8..3).prop_map(|(a, b, p)| half_turn_from_point(a, b, p)),
        1 => (0usize..8).prop_map(|i| {
            // The identity, its negation and the half turns about the axes, with both signs.
            let mut c = [0i64; 4];
            if let Some(e) = c.get_mut(i % 4) {
                *e = if i < 4 { 1 } else { -1 };
            }
            let [x, y, z, w] = c.map(Rat::int);
            Quat::new(x, y, z, w)
        }),
    ]
}

/// A rational unit quaternion of a rotation by less than 45° (`h_w ≥ 0.93`), so that `h²` and
/// `h⁴` still have non-negative scalar parts.
fn small_rotation() -> impl Strategy<Value = Quat<Rat>> {
    let small = || (-10i64..=10, 90i64..=100).prop_map(|(n, d)| Rat::ratio(n, d));
    (small(), small(), small()).prop_map(|(a, b, c)| unit_from_point(a, b, c))
}

/// The proptest configuration: failures are persisted in `proptest-regressions/`, which is
/// committed.
fn config() -> ProptestConfig {
    ProptestConfig {
        failure_persistence: Some(Box::new(
            proptest::test_runner::FileFailurePersistence::Direct(
                "proptest-regressions/geom_laws.txt",
            ),
        )),
        ..ProptestConfig::default()
    }
}

fn mat_rat(n: usize) -> impl Strategy<Value = Mat<Rat>> {
    proptest::collection::vec(rat(), n * n)
        .prop_map(move |data| Mat::new(n, n, data).expect("the shape fits"))
}

fn qf(q: &Quat<Rat>) -> Quat<f64> {
    q.map(Scalar::to_f64)
}

fn mf(m: &Mat<Rat>) -> Mat<f64> {
    m.map(Scalar::to_f64)
}

/// The unit roundoff `u = 2⁻⁵³`.
const U: f64 = f64::EPSILON / 2.0;

/// `|f - e|` for a float `f` and an exact `e`, computed exactly and then rounded.
fn err(f: f64, e: &Rat) -> f64 {
    let f = BigRational::from_float(f).expect("a finite float");
    rational_to_f64(&(f - e.value())).abs()
}

/// The largest componentwise error of a float quaternion against an exact one.
fn qerr(f: &Quat<f64>, e: &Quat<Rat>) -> f64 {
    f.to_array()
        .iter()
        .zip(e.to_array().iter())
        .map(|(a, b)| err(*a, b))
        .fold(0.0, f64::max)
}

/// The componentwise error up to the sign of the quaternion, `min(|f - e|, |f + e|)`.
fn qerr_sign(f: &Quat<f64>, e: &Quat<Rat>) -> f64 {
    qerr(f, e).min(qerr(f, &-e))
}

fn same_up_to_sign(a: &Quat<Rat>, b: &Quat<Rat>) -> bool {
    a == b || *a == -b
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn qdiff_sign(a: &Quat<f64>, b: &Quat<f64>) -> f64 {
    let (a, b) = (a.to_array(), b.to_array());
    let nb = b.map(|c| -c);
    max_abs_diff(&a, &b).min(max_abs_diff(&a, &nb))
}

fn identity3() -> Mat<Rat> {
    Mat::identity(3).expect("3 ≥ 1")
}

// ---------------------------------------------------------------------------------------------
// Exact laws over random rationals.
// ---------------------------------------------------------------------------------------------

proptest! {
    #![proptest_config(config())]

    #[test]
    fn hamilton_product_is_associative(p in quat_rat(), q in quat_rat(), r in quat_rat()) {
        prop_assert_eq!((&p * &q) * r.clone(), p * (q * r));
    }

    #[test]
    fn conjugate_of_product_reverses(p in quat_rat(), q in quat_rat()) {
        prop_assert_eq!((&p * &q).conj(), q.conj() * p.conj());
    }

    #[test]
    fn conjugate_is_an_involution(q in quat_rat()) {
        prop_assert_eq!(q.conj().conj(), q);
    }

    #[test]
    fn norm_is_multiplicative(p in quat_rat(), q in quat_rat()) {
        prop_assert_eq!((&p * &q).norm2(), p.norm2() * q.norm2());
    }

    #[test]
    fn parts_from_conjugate(q in quat_rat()) {
        // The lecture's scalar part ½(q + q*) and vector part ½(q - q*).
        let half = Rat::ratio(1, 2);
        prop_assert_eq!((&q + &q.conj()).scale(&half), Quat::from_scalar(q.scalar()));
        prop_assert_eq!((&q - &q.conj()).scale(&half), Quat::from_vector(q.vector()));
    }

    #[test]
    fn product_matches_vector_form(p in quat_rat(), q in quat_rat()) {
        // The lecture's Eq. 1 in the usual order: pq = (p_w q_v + q_w p_v + p_v × q_v, p_w q_w - p_v · q_v).
        let (pv, qv, pw, qw) = (p.vector(), q.vector(), p.scalar(), q.scalar());
        let v = qv.scale(&pw) + pv.scale(&qw) + pv.cross(&qv);
        let w = pw * qw - pv.dot(&qv);
        prop_assert_eq!(p * q, Quat::from_parts(v, w));
    }

    #[test]
    fn inverse_and_powers(q in quat_rat()) {
        prop_assume!(q.norm2().zero_status() == Some(false));
        prop_assert_eq!(&q * &q.inverse(), Quat::one());
        prop_assert_eq!(q.pow(3), &(&q * &q) * &q);
        prop_assert_eq!(q.pow(0), Quat::one());
        prop_assert_eq!(q.pow(-2) * q.pow(2), Quat::one());
        prop_assert_eq!(q.pow(-1), q.inverse());
    }

    #[test]
    fn matrix_is_even(q in unit_rat()) {
        prop_assert_eq!(matrix(&q), matrix(&-&q));
    }

    #[test]
    fn matrix_is_a_homomorphism(p in unit_rat(), q in unit_rat()) {
        prop_assert_eq!(matrix(&(&p * &q)), matrix(&p).mul(&matrix(&q)).expect("3×3 · 3×3"));
    }

    #[test]
    fn matrix_rotates_like_qpq_star(q in unit_rat(), v in vec_rat()) {
        prop_assert_eq!(matrix(&q).mul_vec3(&v).expect("3×3 · 3"), q.rotate_vector(&v));
        // The rotation of a pure quaternion is pure.
        prop_assert_eq!(q.rotate(&Quat::from_vector(v)).scalar(), Rat::zero());
    }

    #[test]
    fn matrix_is_orthogonal_with_determinant_one(q in unit_rat()) {
        let m = matrix(&q);
        prop_assert_eq!(m.transpose().mul(&m).expect("3×3 · 3×3"), identity3());
        prop_assert_eq!(m.det().expect("square"), Rat::one());
        prop_assert_eq!(m.inverse().expect("invertible"), m.transpose());
    }

    #[test]
    fn robust_extraction_inverts_matrix(q in unit_rat()) {
        let m = matrix(&q);
        let r = quat_from_matrix_robust(&m).expect("decided for numbers");
        prop_assert!(same_up_to_sign(&r, &q), "{:?} is not ±{:?}", r, q);
        let r4 = quat_from_matrix_robust(&homogeneous(&m).expect("3×3")).expect("decided");
        prop_assert_eq!(r4, r);
        // Every branch whose selector is positive inverts `matrix` too, under its side condition.
        for b in robust_branches(&m).expect("3×3") {
            prop_assert_eq!(b.selector.clone(), match b.largest {
                Component::W => q.w.square(),
                Component::X => q.x.square(),
                Component::Y => q.y.square(),
                Component::Z => q.z.square(),
            }.scale(4));
            if b.selector.compare(&Rat::zero()) == Some(Ordering::Greater) {
                prop_assert!(same_up_to_sign(&b.q, &q));
                prop_assert_eq!(b.divisor.zero_status(), Some(false));
            }
        }
        prop_assert!(robust_choice(&m).is_ok());
    }

    #[test]
    fn lecture_extraction_inverts_matrix_or_reports_half_turn(q in unit_rat()) {
        let m = matrix(&q);
        let m4 = homogeneous(&m).expect("3×3");
        match q.w.zero_status() {
            Some(true) => {
                prop_assert_eq!(quat_from_matrix(&m), Err(GeomError::HalfTurn));
                prop_assert_eq!(quat_from_matrix(&m4), Err(GeomError::HalfTurn));
            }
            _ => {
                let e = quat_from_matrix(&m).expect("q_w ≠ 0");
                // The principal root makes q_w positive, so the result is q or -q.
                let expected = if q.w.compare(&Rat::zero()) == Some(Ordering::Less) { -&q } else { q.clone() };
                prop_assert_eq!(&e.q, &expected);
                prop_assert_eq!(&e.side_condition, &expected.w);
                prop_assert_eq!(quat_from_matrix(&m4).expect("q_w ≠ 0"), e);
            }
        }
    }

    #[test]
    fn axis_angle_is_unit_and_round_trips(q in unit_rat()) {
        match axis_angle_from_quat(&q) {
            Err(e) => {
                prop_assert_eq!(e, GeomError::NoAxis);
                prop_assert_eq!(q.vector(), Vec3::zero());
            }
            Ok((u, c, s)) => {
                // The axis is exact only when ‖q_v‖ is rational; otherwise the marker shows.
                if s.0.is_some() {
                    prop_assert_eq!(u.norm2(), Rat::one());
                    prop_assert_eq!(axis_angle(&u, c, s), q);
                }
            }
        }
    }

    #[test]
    fn determinant_is_multiplicative(
        (a, b) in (1usize..=6).prop_flat_map(|n| (mat_rat(n), mat_rat(n)))
    ) {
        // Sizes up to 4 use cofactor expansion and larger ones the Berkowitz algorithm.
        let n = a.rows();
        let ab = a.mul(&b).expect("n×n · n×n");
        prop_assert_eq!(ab.det().expect("square"), a.det().expect("square") * b.det().expect("square"));
        prop_assert_eq!(a.transpose().det().expect("square"), a.det().expect("square"));
        prop_assert_eq!(a.det().expect("square"), reference_det(&a));
        if a.det().expect("square").zero_status() == Some(false) {
            let id = Mat::identity(n).expect("n ≥ 1");
            prop_assert_eq!(a.mul(&a.inverse().expect("invertible")).expect("fits"), id.clone());
            prop_assert_eq!(a.pow(-2).expect("invertible").mul(&a.pow(2).expect("square")).expect("fits"), id);
        }
        prop_assert_eq!(a.pow(3).expect("square"), a.mul(&a).and_then(|aa| aa.mul(&a)).expect("fits"));
        prop_assert_eq!(a.trace().expect("square") + b.trace().expect("square"), a.add(&b).and_then(|s| s.trace()).expect("fits"));
    }

    #[test]
    fn exact_slerp_halves_the_arc(q0 in unit_rat(), h in small_rotation()) {
        // With q1 = q0 h⁴ the halvings have the rational midpoints q0 h² and q0 h when the angles
        // are small enough that every dot product on the way is non-negative.
        let h = if h.w.compare(&Rat::zero()) == Some(Ordering::Less) { -&h } else { h };
        let h2 = &h * &h;
        let h4 = &h2 * &h2;
        let nonneg = |x: &Rat| x.compare(&Rat::zero()) != Some(Ordering::Less);
        prop_assume!(nonneg(&h2.w) && nonneg(&h4.w));
        let q1 = &q0 * &h4;
        prop_assert_eq!(slerp(&q0, &q1, &Rat::ratio(1, 2)), Ok(&q0 * &h2));
        prop_assert_eq!(slerp(&q0, &q1, &Rat::ratio(1, 4)), Ok(&q0 * &h));
        prop_assert_eq!(slerp(&q0, &q1, &Rat::ratio(3, 4)), Ok(&(&q0 * &h2) * &h));
        prop_assert_eq!(slerp(&q0, &q1, &Rat::zero()), Ok(q0.clone()));
        prop_assert_eq!(slerp(&q0, &q1, &Rat::one()), Ok(q1.clone()));
        // slerp never negates an end; the shortest-arc variant replaces the far end by its
        // negation when that is the shorter way.
        let far = -&q1;
        prop_assert_eq!(slerp(&q0, &far, &Rat::one()), Ok(far.clone()));
        prop_assert_eq!(slerp_shortest(&q0, &far, &Rat::ratio(1, 2)), Ok(&q0 * &h2));
        prop_assert_eq!(slerp_shortest(&q0, &far, &Rat::one()), Ok(q1.clone()));
        prop_assert_eq!(slerp_shortest(&q0, &q1, &Rat::ratio(1, 4)), Ok(&q0 * &h));
        // The arc from q0 to -q1 is the other way round the great circle through q0 and q1:
        // its midpoint is orthogonal to the midpoint of the arc to q1 (when both are defined).
        let (f0, f1) = (qf(&q0), qf(&far));
        if (&f0 + &f1).norm() > 1e-6 {
            let other = slerp(&f0, &f1, &0.5).expect("not antipodal");
            prop_assert!(other.dot(&qf(&(&q0 * &h2))).abs() <= 1e-9);
        }
    }

    #[test]
    fn slerp_is_shoemakes_formula(q0 in unit_rat(), q1 in unit_rat(), k in 0u64..=16) {
        // For every pair of ends, also with q0 · q1 < 0, the halving (generic, in f64) and the
        // sine formula agree; the ends are reproduced exactly, and the result is unit.
        let (a, b) = (qf(&q0), qf(&q1));
        let t = k as f64 / 16.0;
        if (&a + &b).norm() > 1e-3 {
            let ours = slerp(&a, &b, &t).expect("dyadic t, ends not antipodal");
            let sine = slerp_f64(&a, &b, t);
            prop_assert!(max_abs_diff(&ours.to_array(), &sine.to_array()) <= 1e-9);
            prop_assert!((ours.norm2() - 1.0).abs() <= 1e-12);
            // q0 (q0* q1)^t stays on the arc: the angle to q0 is t times the whole angle.
            let omega = 2.0 * (&a - &b).norm().atan2((&a + &b).norm());
            let part = 2.0 * (&a - &ours).norm().atan2((&a + &ours).norm());
            prop_assert!((part - t * omega).abs() <= 1e-9);
        }
        prop_assert_eq!(slerp_f64(&a, &b, 0.0), a.clone());
        prop_assert_eq!(slerp_f64(&a, &b, 1.0), b.clone());
        prop_assert_eq!(slerp(&q0, &q1, &Rat::zero()), Ok(q0.clone()));
        prop_assert_eq!(slerp(&q0, &q1, &Rat::one()), Ok(q1.clone()));
        // The shortest-arc variant is slerp to ±q1 with a non-negative dot product.
        let end = if a.dot(&b) < 0.0 { -&b } else { b.clone() };
        prop_assert_eq!(slerp_shortest_f64(&a, &b, t), slerp_f64(&a, &end, t));
        let exact_end = if q0.dot(&q1).compare(&Rat::zero()) == Some(Ordering::Less) { -&q1 } else { q1.clone() };
        prop_assert_eq!(slerp_shortest(&q0, &q1, &Rat::one()), Ok(exact_end));
    }
}

/// The determinant by the Leibniz formula over all permutations, as an independent reference.
fn reference_det(a: &Mat<Rat>) -> Rat {
    fn perms(n: usize) -> Vec<Vec<usize>> {
        if n == 0 {
            return vec![vec![]];
        }
        let mut out = Vec::new();
        for p in perms(n - 1) {
            for i in 0..n {
                let mut q = p.clone();
                q.insert(i, n - 1);
                out.push(q);
            }
        }
        out
    }
    let n = a.rows();
    let mut total = Rat::zero();
    for p in perms(n) {
        let inversions = (0..n)
            .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
            .filter(|&(i, j)| p[i] > p[j])
            .count();
        let mut term = Rat::one();
        for (r, &c) in p.iter().enumerate() {
            term = term * a.get(r + 1, c + 1).expect("inside").clone();
        }
        total = if inversions % 2 == 0 {
            total + term
        } else {
            total - term
        };
    }
    total
}

// ---------------------------------------------------------------------------------------------
// f64 against the exact value, with stated bounds.
// ---------------------------------------------------------------------------------------------

proptest! {
    #![proptest_config(config())]

    /// Each component of `pq` is a sum of four products `±p_a q_b` over a permutation `b(a)`;
    /// with the two input roundings, the product and three additions every term carries at most
    /// six roundings, so the error is at most `γ_6 Σ|p_a q_b| ≤ γ_6 ‖p‖ ‖q‖` (Cauchy–Schwarz).
    /// Asserted: `≤ 7u ‖p‖ ‖q‖`, the extra `u` covering the evaluation of the bound in `f64`.
    #[test]
    fn float_product_within_bound(p in quat_rat(), q in quat_rat()) {
        let (pf, qf_) = (qf(&p), qf(&q));
        let bound = 7.0 * U * pf.norm() * qf_.norm();
        prop_assert!(qerr(&(pf * qf_), &(p * q)) <= bound);
    }

    /// `‖q‖²` is a sum of four non-negative terms with at most six roundings each, so its
    /// relative error is at most `γ_6`. Asserted: `≤ 7u ‖q‖²`. The conjugate only negates, so its
    /// error is the input rounding, `≤ u |q_i|`.
    #[test]
    fn float_norm_and_conjugate_within_bound(q in quat_rat()) {
        let f = qf(&q);
        let n2 = q.norm2();
        prop_assert!(err(f.norm2(), &n2) <= 7.0 * U * n2.to_f64());
        for (c, e) in f.conj().to_array().iter().zip(q.conj().to_array().iter()) {
            prop_assert!(err(*c, e) <= U * e.to_f64().abs());
        }
    }

    /// For a unit `q`: an off-diagonal entry `2(q_a q_b ± q_c q_d)` has error
    /// `≤ 2γ_4 (|q_a q_b| + |q_c q_d|) ≤ γ_4`, and a diagonal entry `1 - 2(q_a² + q_b²)` has error
    /// `≤ 2γ_4 + u (1 + 2(1 + γ_4)) ≈ 11u`. Asserted: every entry within `12u`.
    #[test]
    fn float_matrix_within_bound(q in unit_rat()) {
        let (mf_, me) = (matrix(&qf(&q)), matrix(&q));
        for (a, b) in mf_.entries().iter().zip(me.entries()) {
            prop_assert!(err(*a, b) <= 12.0 * U);
        }
    }

    /// `q (v, 0) q*` is two Hamilton products: the first has componentwise error
    /// `≤ γ_6 ‖q‖ ‖v‖` (so `≤ 2γ_6 ‖q‖ ‖v‖` in norm), the second adds
    /// `(1 + γ_5) · 2γ_6 ‖q‖² ‖v‖ + γ_5 ‖q‖² ‖v‖ ≈ 17u ‖v‖` for a unit `q`. Asserted: `≤ 18u ‖v‖`.
    #[test]
    fn float_rotation_within_bound(q in unit_rat(), v in vec_rat()) {
        let (f, e) = (qf(&q).rotate_vector(&v.map(Scalar::to_f64)), q.rotate_vector(&v));
        let bound = 18.0 * U * v.map(Scalar::to_f64).norm();
        for (a, b) in f.to_array().iter().zip(e.to_array().iter()) {
            prop_assert!(err(*a, b) <= bound);
        }
    }

    /// An entry of a 3×3 product `Σ_k a_ik b_kj` has at most five roundings per term (two inputs,
    /// the product, two additions): error `≤ γ_5 Σ_k |a_ik| |b_kj|`. Asserted: `≤ 6u (|A| |B|)_ij`.
    /// The 3×3 determinant by cofactors has at most eight roundings per triple product (three
    /// inputs, two products, the inner difference and two outer additions): error
    /// `≤ γ_8 perm(|A|)`. Asserted: `≤ 9u perm(|A|)`.
    #[test]
    fn float_matrix_product_and_det_within_bound(a in mat_rat(3), b in mat_rat(3)) {
        let (af, bf) = (mf(&a), mf(&b));
        let p = af.mul(&bf).expect("fits");
        let e = a.mul(&b).expect("fits");
        let abs = |m: &Mat<f64>| m.map(|x| x.abs());
        let mag = abs(&af).mul(&abs(&bf)).expect("fits");
        for ((x, y), m) in p.entries().iter().zip(e.entries()).zip(mag.entries()) {
            prop_assert!(err(*x, y) <= 6.0 * U * m);
        }
        let g = |r: usize, c: usize| af.get(r, c).map_or(0.0, |x| x.abs());
        let perm = g(1, 1) * (g(2, 2) * g(3, 3) + g(2, 3) * g(3, 2))
            + g(1, 2) * (g(2, 1) * g(3, 3) + g(2, 3) * g(3, 1))
            + g(1, 3) * (g(2, 1) * g(3, 2) + g(2, 2) * g(3, 1));
        prop_assert!(err(af.det().expect("square"), &a.det().expect("square")) <= 9.0 * U * perm);
    }

    /// The robust extraction from the `f64` images of a rotation matrix's entries (`|m_ij| ≤ 1`):
    /// the chosen selector `s ≥ 1` carries `≤ 4γ_4 ≈ 16u`, its root `r ∈ [1, 2]` then `≤ 10u`, the
    /// component `r/2` `≤ 5u`, and a quotient `(m_a ± m_b)/(2r)` `≤ 4u/2 + 2 · 20u/4 + u = 13u`.
    /// Where the float picks another branch because two selectors nearly tie, that branch's
    /// selector is still `≥ 1 - 32u` and the result may have the other sign. Asserted: each
    /// component within `16u` of `±q`. The lecture's extraction obeys the same bound where
    /// `4 q_w² ≥ 1`.
    #[test]
    fn float_extractions_within_bound(q in unit_rat()) {
        let m = matrix(&q);
        let f = quat_from_matrix_robust(&mf(&m)).expect("floats are ordered");
        prop_assert!(qerr_sign(&f, &q) <= 16.0 * U);
        if q.w.square().scale(4).compare(&Rat::one()) != Some(Ordering::Less) {
            let e = quat_from_matrix(&mf(&m)).expect("q_w ≠ 0");
            prop_assert!(qerr_sign(&e.q, &q) <= 16.0 * U);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Against nalgebra, within 1e-12.
// ---------------------------------------------------------------------------------------------

/// The tolerance for agreement with nalgebra: both sides are backward-stable evaluations of the
/// same formulas on values of size about 1, so they agree to a few ulps; `1e-12` leaves a wide
/// margin and still catches any wrong sign, order or convention.
const NALGEBRA_TOL: f64 = 1e-12;

fn axis() -> impl Strategy<Value = Vector3<f64>> {
    (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0)
        .prop_filter("not too short", |(x, y, z)| x * x + y * y + z * z > 0.01)
        .prop_map(|(x, y, z)| Vector3::new(x, y, z).normalize())
}

fn unit_f64() -> impl Strategy<Value = UnitQuaternion<f64>> {
    (axis(), -6.0f64..6.0)
        .prop_map(|(u, t)| UnitQuaternion::from_axis_angle(&Unit::new_unchecked(u), t))
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn axis_angle_matches_nalgebra(u in axis(), theta in -7.0f64..7.0) {
        let ours = axis_angle(&Vec3::from_nalgebra(&u), (theta / 2.0).cos(), (theta / 2.0).sin());
        let theirs = Quat::from_unit_quaternion(&UnitQuaternion::from_axis_angle(&Unit::new_unchecked(u), theta));
        prop_assert!(max_abs_diff(&ours.to_array(), &theirs.to_array()) <= NALGEBRA_TOL);
    }

    #[test]
    fn product_and_rotation_match_nalgebra(p in unit_f64(), q in unit_f64(), v in axis()) {
        let (pq, qq) = (Quat::from_unit_quaternion(&p), Quat::from_unit_quaternion(&q));
        let theirs = Quat::from_unit_quaternion(&(p * q));
        prop_assert!(max_abs_diff(&(pq * qq.clone()).to_array(), &theirs.to_array()) <= NALGEBRA_TOL);
        let ours_v = qq.rotate_vector(&Vec3::from_nalgebra(&v));
        let theirs_v = Vec3::from_nalgebra(&(q * v));
        prop_assert!(max_abs_diff(&ours_v.to_array(), &theirs_v.to_array()) <= NALGEBRA_TOL);
    }

    #[test]
    fn matrix_matches_nalgebra(q in unit_f64()) {
        let ours = matrix(&Quat::from_unit_quaternion(&q));
        let theirs = Mat::from_matrix3(q.to_rotation_matrix().matrix());
        prop_assert!(max_abs_diff(ours.entries(), theirs.entries()) <= NALGEBRA_TOL);
        prop_assert_eq!(ours.to_matrix3().expect("3×3"), Matrix3Like::from(&ours).0);
    }

    #[test]
    fn extraction_matches_nalgebra(q in unit_f64()) {
        let m = Mat::from_matrix3(q.to_rotation_matrix().matrix());
        let ours = quat_from_matrix_robust(&m).expect("floats are ordered");
        let rot = Rotation3::from_matrix_unchecked(m.to_matrix3().expect("3×3"));
        let theirs = Quat::from_unit_quaternion(&UnitQuaternion::from_rotation_matrix(&rot));
        prop_assert!(qdiff_sign(&ours, &theirs) <= NALGEBRA_TOL);
        prop_assert!(qdiff_sign(&ours, &Quat::from_unit_quaternion(&q)) <= NALGEBRA_TOL);
    }

    #[test]
    fn slerp_matches_nalgebra(p in unit_f64(), q in unit_f64(), t in 0.0f64..=1.0, k in 0u64..=64) {
        let (pq, qq) = (Quat::from_unit_quaternion(&p), Quat::from_unit_quaternion(&q));
        // nalgebra refuses (or panics) when the ends are nearly equal or opposite.
        // nalgebra's slerp takes the shortest arc, like `slerp_shortest`.
        if let Some(theirs) = p.try_slerp(&q, t, 1e-6) {
            let theirs = Quat::from_unit_quaternion(&theirs);
            prop_assert!(max_abs_diff(&slerp_shortest_f64(&pq, &qq, t).to_array(), &theirs.to_array()) <= NALGEBRA_TOL);
        }
        let td = k as f64 / 64.0;
        if let Some(theirs) = p.try_slerp(&q, td, 1e-6) {
            let ours = slerp_shortest(&pq, &qq, &td).expect("dyadic t");
            let theirs = Quat::from_unit_quaternion(&theirs);
            prop_assert!(max_abs_diff(&ours.to_array(), &theirs.to_array()) <= NALGEBRA_TOL);
            prop_assert!(max_abs_diff(&ours.to_array(), &slerp_shortest_f64(&pq, &qq, td).to_array()) <= NALGEBRA_TOL);
        }
    }

    #[test]
    fn axis_angle_matrix_is_rodrigues(u in axis(), theta in -7.0f64..7.0) {
        // R = cos θ I + sin θ [u]× + (1 - cos θ) u uᵀ.
        let (c, s) = (theta.cos(), theta.sin());
        let m = matrix(&axis_angle(&Vec3::from_nalgebra(&u), (theta / 2.0).cos(), (theta / 2.0).sin()));
        let cross = nalgebra::Matrix3::new(0.0, -u.z, u.y, u.z, 0.0, -u.x, -u.y, u.x, 0.0);
        let r = nalgebra::Matrix3::identity() * c + cross * s + u * u.transpose() * (1.0 - c);
        prop_assert!(max_abs_diff(m.entries(), Mat::from_matrix3(&r).entries()) <= NALGEBRA_TOL);
    }

    #[test]
    fn axis_angle_round_trips_in_f64(u in axis(), theta in 0.01f64..6.2) {
        let q = axis_angle(&Vec3::from_nalgebra(&u), (theta / 2.0).cos(), (theta / 2.0).sin());
        let (v, c, s) = axis_angle_from_quat(&q).expect("a nonzero vector part");
        prop_assert!((c - (theta / 2.0).cos()).abs() <= NALGEBRA_TOL);
        prop_assert!((s - (theta / 2.0).sin()).abs() <= NALGEBRA_TOL);
        prop_assert!(max_abs_diff(&v.to_array(), &[u.x, u.y, u.z]) <= 1e-10);
    }
}

/// The nalgebra matrix built entry by entry, to check the row-major conversion independently.
struct Matrix3Like(nalgebra::Matrix3<f64>);

impl From<&Mat<f64>> for Matrix3Like {
    fn from(m: &Mat<f64>) -> Self {
        let e = |r, c| *m.get(r, c).expect("inside");
        Matrix3Like(nalgebra::Matrix3::new(
            e(1, 1),
            e(1, 2),
            e(1, 3),
            e(2, 1),
            e(2, 2),
            e(2, 3),
            e(3, 1),
            e(3, 2),
            e(3, 3),
        ))
    }
}

// ---------------------------------------------------------------------------------------------
// Examples from the lecture and edge cases.
// ---------------------------------------------------------------------------------------------

#[test]
fn half_turn_about_x() {
    let m = rot_x(Rat::int(-1), Rat::int(0));
    let e = Quat::new(Rat::one(), Rat::zero(), Rat::zero(), Rat::zero());
    let r = quat_from_matrix_robust(&m).expect("decided");
    assert!(same_up_to_sign(&r, &e), "{r:?}");
    assert_eq!(robust_choice(&m), Ok(Component::X));
    assert_eq!(quat_from_matrix(&m), Err(GeomError::HalfTurn));
    assert_eq!(
        quat_from_matrix(&homogeneous(&m).expect("3×3")),
        Err(GeomError::HalfTurn)
    );

    let mf = rot_x(-1.0_f64, 0.0);
    let rf = quat_from_matrix_robust(&mf).expect("decided");
    assert!(
        qdiff_sign(&rf, &Quat::new(1.0, 0.0, 0.0, 0.0)) == 0.0,
        "{rf:?}"
    );
    assert_eq!(quat_from_matrix(&mf), Err(GeomError::HalfTurn));
}

#[test]
fn quarter_turn_about_z() {
    let m = rot_z(Rat::int(0), Rat::int(1));
    let rows: Vec<Vec<Rat>> = vec![
        vec![Rat::int(0), Rat::int(-1), Rat::int(0)],
        vec![Rat::int(1), Rat::int(0), Rat::int(0)],
        vec![Rat::int(0), Rat::int(0), Rat::int(1)],
    ];
    assert_eq!(m, Mat::from_rows(rows).expect("3×3"));
    assert_eq!(m.get(2, 1), Some(&Rat::int(1)));
    assert_eq!(m.get(1, 2), Some(&Rat::int(-1)));
    // The column-vector convention: R_z(90°) takes e_x to e_y.
    let ex = Vec3::new(Rat::one(), Rat::zero(), Rat::zero());
    assert_eq!(
        m.mul_vec3(&ex),
        Ok(Vec3::new(Rat::zero(), Rat::one(), Rat::zero()))
    );
    // Its quaternion is (0, 0, √2/2, √2/2); in f64 the matrix of that quaternion is R_z(90°).
    let h = std::f64::consts::FRAC_1_SQRT_2;
    let q = axis_angle(&Vec3::new(0.0, 0.0, 1.0), h, h);
    let mq = matrix(&q);
    assert!(max_abs_diff(mq.entries(), rot_z(0.0_f64, 1.0).entries()) <= 4.0 * f64::EPSILON);
    let e = quat_from_matrix(&rot_z(0.0_f64, 1.0)).expect("q_w ≠ 0");
    assert!(max_abs_diff(&e.q.to_array(), &[0.0, 0.0, h, h]) <= 4.0 * f64::EPSILON);
    assert!((e.side_condition - h).abs() <= 4.0 * f64::EPSILON);
}

#[test]
fn rotation_matrices_follow_the_column_vector_convention() {
    let (c, s) = (Rat::ratio(3, 5), Rat::ratio(4, 5));
    for m in [
        rot_x(c.clone(), s.clone()),
        rot_y(c.clone(), s.clone()),
        rot_z(c.clone(), s.clone()),
    ] {
        assert_eq!(m.det(), Ok(Rat::one()));
        assert_eq!(m.transpose().mul(&m), Ok(identity3()));
    }
    // R_y takes e_z to (s, 0, c) and R_x takes e_y to (0, c, s).
    let ez = Vec3::new(Rat::zero(), Rat::zero(), Rat::one());
    assert_eq!(
        rot_y(c.clone(), s.clone()).mul_vec3(&ez),
        Ok(Vec3::new(s.clone(), Rat::zero(), c.clone()))
    );
    let ey = Vec3::new(Rat::zero(), Rat::one(), Rat::zero());
    assert_eq!(
        rot_x(c.clone(), s.clone()).mul_vec3(&ey),
        Ok(Vec3::new(Rat::zero(), c.clone(), s.clone()))
    );
    // The lecture's Euler transform R_x(45°) R_y(60°) R_z(-45°) in f64 is a rotation.
    let h = std::f64::consts::FRAC_1_SQRT_2;
    let r3 = 3.0_f64.sqrt() / 2.0;
    let e = rot_x(h, h)
        .mul(&rot_y(0.5, r3))
        .and_then(|m| m.mul(&rot_z(h, -h)))
        .expect("3×3");
    assert!((e.det().expect("square") - 1.0).abs() < 1e-15);
    let h4 = homogeneous(&e).expect("3×3");
    assert_eq!(h4.get(4, 4), Some(&1.0));
    assert_eq!(h4.get(1, 4), Some(&0.0));
    assert_eq!(h4.det().map(|d| (d - 1.0).abs() < 1e-15), Ok(true));
}

#[test]
fn shape_errors_are_values() {
    let a = Mat::new(2, 3, vec![1.0_f64; 6]).expect("2×3");
    assert_eq!(
        a.mul(&a),
        Err(GeomError::ShapeMismatch {
            op: "multiply",
            left: (2, 3),
            right: (2, 3)
        })
    );
    assert!(a.mul(&a.transpose()).is_ok());
    assert!(matches!(
        a.add(&a.transpose()),
        Err(GeomError::ShapeMismatch { .. })
    ));
    assert!(matches!(a.trace(), Err(GeomError::NotSquare { .. })));
    assert!(matches!(a.det(), Err(GeomError::NotSquare { .. })));
    assert!(matches!(a.pow(2), Err(GeomError::NotSquare { .. })));
    assert!(matches!(
        quat_from_matrix(&a),
        Err(GeomError::WrongShape { .. })
    ));
    assert!(matches!(
        quat_from_matrix_robust(&a),
        Err(GeomError::WrongShape { .. })
    ));
    assert!(matches!(homogeneous(&a), Err(GeomError::WrongShape { .. })));
    assert!(matches!(a.to_matrix3(), Err(GeomError::WrongShape { .. })));
    assert_eq!(
        Mat::new(2, 2, vec![1.0_f64; 3]),
        Err(GeomError::WrongEntryCount {
            rows: 2,
            cols: 2,
            len: 3
        })
    );
    assert_eq!(Mat::<f64>::new(0, 2, vec![]), Err(GeomError::EmptyMatrix));
    assert_eq!(
        Mat::from_rows(vec![vec![1.0_f64], vec![1.0, 2.0]]),
        Err(GeomError::RaggedRows)
    );
    assert_eq!(Mat::<f64>::identity(0), Err(GeomError::EmptyMatrix));
    assert_eq!(a.get(0, 1), None);
    assert_eq!(a.get(3, 1), None);
    assert_eq!(a.get(2, 4), None);
    assert_eq!(a.get(2, 3), Some(&1.0));
    let singular = Mat::new(2, 2, vec![1.0_f64, 2.0, 2.0, 4.0]).expect("2×2");
    assert_eq!(singular.inverse(), Err(GeomError::Singular));
    assert_eq!(singular.pow(-1), Err(GeomError::Singular));
    assert_eq!(a.row(2), Some(&[1.0, 1.0, 1.0][..]));
    assert!(Mat::column(&Vec3::new(1.0, 2.0, 3.0)).to_vec3().is_ok());
    assert!(a.to_vec3().is_err());
    let mats = [
        Mat::from_rows(vec![vec![1.0_f64]]).expect("1×1"),
        Mat::identity(2).expect("2×2"),
    ];
    assert!(matches!(
        lerp(&mats[0], &mats[1], &0.5),
        Err(GeomError::ShapeMismatch { .. })
    ));
}

#[test]
fn error_messages_are_lowercase_without_a_final_period() {
    let errors = [
        GeomError::EmptyMatrix,
        GeomError::WrongEntryCount {
            rows: 2,
            cols: 2,
            len: 3,
        },
        GeomError::RaggedRows,
        GeomError::ShapeMismatch {
            op: "multiply",
            left: (2, 3),
            right: (2, 3),
        },
        GeomError::NotSquare {
            op: "trace",
            shape: (2, 3),
        },
        GeomError::WrongShape {
            op: "homogeneous",
            expected: "a 3×3 matrix",
            shape: (2, 3),
        },
        GeomError::Singular,
        GeomError::HalfTurn,
        GeomError::BranchUndecided,
        GeomError::SlerpSignUndecided,
        GeomError::SlerpAntipodal,
        GeomError::SlerpParameter { t: 0.3 },
        GeomError::NoAxis,
    ];
    for e in errors {
        let s = e.to_string();
        let first = s.chars().next().expect("a message");
        assert!(first.is_lowercase(), "{s}");
        assert!(!s.ends_with('.'), "{s}");
    }
    assert!(GeomError::HalfTurn.to_string().contains("half turn"));
    assert!(GeomError::BranchUndecided
        .to_string()
        .contains("not decided"));
}

#[test]
fn slerp_parameters_and_ends() {
    let q0 = Quat::new(Rat::zero(), Rat::zero(), Rat::zero(), Rat::one());
    let q1 = Quat::new(Rat::zero(), Rat::zero(), Rat::ratio(3, 5), Rat::ratio(4, 5));
    // 1/3 is not dyadic, and values outside [0, 1] are refused.
    assert!(matches!(
        slerp(&q0, &q1, &Rat::ratio(1, 3)),
        Err(GeomError::SlerpParameter { .. })
    ));
    assert!(matches!(
        slerp(&q0, &q1, &Rat::ratio(3, 2)),
        Err(GeomError::SlerpParameter { .. })
    ));
    assert!(matches!(
        slerp_dyadic(&q0, &q1, 3, 1),
        Err(GeomError::SlerpParameter { .. })
    ));
    assert!(matches!(
        slerp_dyadic(&q0, &q1, 1, 40),
        Err(GeomError::SlerpParameter { .. })
    ));
    // (0, 0, 3/5, 4/5) is the rotation by 2·atan(3/4) about z; its half is (0, 0, 1/√10, 3/√10),
    // whose norm is irrational, so `Rat` reports the square root with its error marker.
    let half = slerp(&q0, &q1, &Rat::ratio(1, 2)).expect("dyadic");
    assert_eq!(half.z.0, None);
    // With q1 = (0, 0, 24/25, 7/25) = h² for h = (0, 0, 3/5, 4/5) the half is exactly h.
    let h2 = &q1 * &q1;
    assert_eq!(slerp(&q0, &h2, &Rat::ratio(1, 2)), Ok(q1.clone()));
    // In f64 the halving agrees with the sine formula.
    let (a, b) = (qf(&q0), qf(&q1));
    for k in 0..=8u64 {
        let t = k as f64 / 8.0;
        let x = slerp_dyadic(&a, &b, k, 3).expect("dyadic");
        assert!(max_abs_diff(&x.to_array(), &slerp_f64(&a, &b, t).to_array()) <= 1e-15);
    }
    // Equal ends give that end, also in the sine formula.
    assert_eq!(slerp_f64(&a, &a, 0.3), a);
    // With q0 · q1 < 0 slerp still ends at q1, and only slerp_shortest ends at -q1.
    let q2 = Quat::new(
        Rat::zero(),
        Rat::zero(),
        Rat::ratio(3, 5),
        Rat::ratio(-4, 5),
    );
    assert_eq!(slerp(&q0, &q2, &Rat::one()), Ok(q2.clone()));
    assert_eq!(slerp_shortest(&q0, &q2, &Rat::one()), Ok(-&q2));
    assert_eq!(slerp_shortest(&q0, &q2, &Rat::zero()), Ok(q0.clone()));
    // The midpoint of the arc from 1 to (0, 0, 24/25, -7/25) is (0, 0, 4/5, 3/5), the rotation
    // by more than 90° about z; the shortest arc goes to (0, 0, -24/25, 7/25) instead.
    let q3 = Quat::new(
        Rat::zero(),
        Rat::zero(),
        Rat::ratio(24, 25),
        Rat::ratio(-7, 25),
    );
    let long_half = Quat::new(Rat::zero(), Rat::zero(), Rat::ratio(4, 5), Rat::ratio(3, 5));
    let short_half = Quat::new(
        Rat::zero(),
        Rat::zero(),
        Rat::ratio(-3, 5),
        Rat::ratio(4, 5),
    );
    assert_eq!(slerp(&q0, &q3, &Rat::ratio(1, 2)), Ok(long_half.clone()));
    assert_eq!(
        slerp_shortest(&q0, &q3, &Rat::ratio(1, 2)),
        Ok(short_half.clone())
    );
    let f = slerp_f64(&qf(&q0), &qf(&q3), 0.5);
    assert!(max_abs_diff(&f.to_array(), &qf(&long_half).to_array()) <= 1e-15);
    let f = slerp_shortest_f64(&qf(&q0), &qf(&q3), 0.5);
    assert!(max_abs_diff(&f.to_array(), &qf(&short_half).to_array()) <= 1e-15);
    // A dot product of zero keeps q1.
    let qx = Quat::new(Rat::one(), Rat::zero(), Rat::zero(), Rat::zero());
    assert_eq!(slerp_shortest(&q0, &qx, &Rat::one()), Ok(qx.clone()));
    // Antipodal ends: only t = 0 and t = 1 are defined.
    let anti = -&q0;
    assert_eq!(slerp(&q0, &anti, &Rat::zero()), Ok(q0.clone()));
    assert_eq!(slerp(&q0, &anti, &Rat::one()), Ok(anti.clone()));
    assert_eq!(
        slerp(&q0, &anti, &Rat::ratio(1, 2)),
        Err(GeomError::SlerpAntipodal)
    );
    assert_eq!(
        slerp_dyadic(&q0, &anti, 3, 3),
        Err(GeomError::SlerpAntipodal)
    );
    assert_eq!(
        slerp_shortest(&q0, &anti, &Rat::ratio(1, 2)),
        Ok(q0.clone())
    );
    let (fa, fb) = (qf(&q0), qf(&anti));
    assert!(slerp_f64(&fa, &fb, 0.5)
        .to_array()
        .iter()
        .all(|c| c.is_nan()));
    assert_eq!(slerp_f64(&fa, &fb, 0.0), fa);
    assert_eq!(slerp_f64(&fa, &fb, 1.0), fb);
    assert_eq!(slerp_shortest_f64(&fa, &fb, 0.5), fa);
}

#[test]
fn lerp_of_every_kind() {
    let t = Rat::ratio(1, 4);
    assert_eq!(
        lerp_scalar(Rat::int(0), Rat::int(8), t.clone()),
        Rat::int(2)
    );
    assert_eq!(
        lerp(&Scal(Rat::int(0)), &Scal(Rat::int(8)), &t),
        Ok(Scal(Rat::int(2)))
    );
    let (p0, p1) = (
        Vec3::new(Rat::int(4), Rat::int(0), Rat::int(0)),
        Vec3::new(Rat::int(0), Rat::int(4), Rat::int(8)),
    );
    assert_eq!(
        lerp(&p0, &p1, &t),
        Ok(Vec3::new(Rat::int(3), Rat::int(1), Rat::int(2)))
    );
    let (q0, q1) = (Quat::from_vector(p0), Quat::from_scalar(Rat::int(4)));
    assert_eq!(
        lerp(&q0, &q1, &t),
        Ok(Quat::new(
            Rat::int(3),
            Rat::int(0),
            Rat::int(0),
            Rat::int(1)
        ))
    );
    let m = identity3();
    assert_eq!(
        lerp(&m, &m.scale(&Rat::int(5)), &t),
        Ok(m.scale(&Rat::int(2)))
    );
}

#[test]
fn nalgebra_conversions_keep_the_component_order() {
    let q = Quat::new(1.0, 2.0, 3.0, 4.0);
    let n = q.to_nalgebra();
    assert_eq!((n.w, n.i, n.j, n.k), (4.0, 1.0, 2.0, 3.0));
    assert_eq!(Quat::from_nalgebra(&n), q);
    let m = Mat::new(2, 3, vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0]).expect("2×3");
    let d = m.to_nalgebra();
    assert_eq!(d[(0, 2)], 3.0);
    assert_eq!(d[(1, 0)], 4.0);
    assert_eq!(Mat::from_nalgebra(&d), Ok(m));
    let u = q.to_unit_quaternion();
    assert!((u.norm() - 1.0).abs() < 1e-15);
}

#[test]
fn symbolic_like_values_leave_branches_undecided() {
    // The error marker of `Rat` compares as undecided, as a symbolic value would.
    let bad = Rat(None);
    let m = Mat::from_rows3([
        [bad.clone(), Rat::zero(), Rat::zero()],
        [Rat::zero(), Rat::one(), Rat::zero()],
        [Rat::zero(), Rat::zero(), Rat::one()],
    ]);
    assert_eq!(quat_from_matrix_robust(&m), Err(GeomError::BranchUndecided));
    assert_eq!(robust_choice(&m), Err(GeomError::BranchUndecided));
    assert!(robust_branches(&m).is_ok());
    let q = Quat::new(bad.clone(), Rat::zero(), Rat::zero(), Rat::one());
    assert_eq!(
        slerp_shortest(&Quat::one(), &q, &Rat::ratio(1, 2)),
        Err(GeomError::SlerpSignUndecided)
    );
    // slerp itself needs no sign: the undecided value travels into the result.
    assert!(slerp(&Quat::one(), &q, &Rat::ratio(1, 2)).is_ok());
}
