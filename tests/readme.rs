//! The library example in README.md, kept true.

use quatlab::exact::ex::Ex;
use quatlab::geom::{matrix, quat_from_matrix_robust, rot_x, Quat};
use quatlab::scalar::Scalar;

#[test]
fn readme_library_example() {
    let half_turn = rot_x(Ex::from_int(-1), Ex::zero());
    let q = quat_from_matrix_robust(&half_turn).expect("decided");
    assert_eq!(q, Quat::new(Ex::one(), Ex::zero(), Ex::zero(), Ex::zero()));
    assert_eq!(matrix(&q), half_turn);
    let r = (Ex::from_int(3) + Ex::from_int(2) * Ex::from_int(2).sqrt()).sqrt();
    assert_eq!(r, Ex::one() + Ex::from_int(2).sqrt());
    let t = quatlab::check::check_source("t.proof", "quaternion p, q\nclaim (p q)* = q* p*\n");
    assert_eq!(quatlab::check::exit_code(&[t]), 0);
}
