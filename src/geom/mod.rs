//! Rotation geometry, each formula written once over any [`Scalar`](crate::scalar::Scalar):
//! quaternions with the lecture's Hamilton product, 3-vectors, small dense matrices, the rotation
//! matrices `R_x`, `R_y`, `R_z`, the quaternion's matrix, the lecture's and a robust extraction
//! of the quaternion from a matrix, axis–angle, `lerp` and `slerp`.
//!
//! Nothing here panics: shape errors and the cases an extraction does not cover are
//! [`GeomError`] values, and arithmetic failures (division by zero, a square root that does not
//! exist) travel inside the scalar, as NaN does in `f64`.
//!
//! ```
//! use quatlab::geom::{matrix, quat_from_matrix_robust, rot_x, Quat};
//!
//! // The half turn about x is q = (1, 0, 0, 0), up to sign.
//! let m = rot_x(-1.0_f64, 0.0);
//! assert_eq!(matrix(&Quat::new(1.0, 0.0, 0.0, 0.0)), m);
//! assert_eq!(quat_from_matrix_robust(&m), Ok(Quat::new(1.0, 0.0, 0.0, 0.0)));
//! ```

mod error;
mod euler;
mod extract;
mod interp;
mod matrix;
mod nalg;
mod quat;
mod vec3;

pub use error::GeomError;
pub use euler::{
    euler, euler_quat, quat_axis, rot_axis, to_euler, to_euler_quat, Angle, Axis, EulerError,
    EulerSeq, EulerSeqError, GimbalLock,
};
pub use extract::{
    matrix, quat_from_matrix, quat_from_matrix_robust, robust_branches, robust_choice, Branch,
    Component, Extraction,
};
pub use interp::{
    lerp, lerp_scalar, shortest_end, slerp, slerp_dyadic, slerp_f64, slerp_shortest,
    slerp_shortest_f64, Linear, Scal, MAX_SLERP_HALVINGS,
};
pub use matrix::{homogeneous, rot_x, rot_y, rot_z, Mat};
pub use quat::{axis_angle, axis_angle_from_quat, Quat};
pub use vec3::Vec3;
