//! Exact numbers: polynomials over ℚ modulo relations, square roots in towers, signs.
pub mod coeff;
pub mod ctx;
pub mod cyclo;
pub(crate) mod diff;
pub mod ex;
pub(crate) mod inverse;
pub(crate) mod point;
pub(crate) mod poly;
pub mod trig;
pub(crate) mod upoly;

// The correctly rounded conversion lives below both scalars, in `crate::num`.
use crate::num as float;
pub use crate::num::rational_to_f64;
