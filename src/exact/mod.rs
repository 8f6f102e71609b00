//! Exact numbers: polynomials over ℚ modulo relations, square roots in towers, signs.
pub mod coeff;
pub mod ctx;
pub mod cyclo;
pub mod diff;
pub mod ex;
pub mod float;
pub mod point;
pub mod poly;
pub mod trig;

pub use float::rational_to_f64;
