//! Order: certificates of non-negativity on the assumption set.
//!
//! [`sos::certify`] proves `f ≥ 0` (or `f > 0`) from known non-negative values modulo the
//! relations of a context, with a certificate whose identity the exact engine checks;
//! [`sdp`] is the floating-point search that proposes candidates, [`linalg`] the exact
//! elimination and `L D Lᵀ` that decide them.
pub mod linalg;
pub mod sdp;
pub mod sos;
