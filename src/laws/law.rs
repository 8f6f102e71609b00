//! The laws of the algebra the structural decision rewrites with. Each law is an identity that
//! the engine itself verifies by expansion ([`Law::proof`], run in `tests/laws.rs` with the
//! structural pass switched off), so the law base is checked, not trusted.

use std::collections::BTreeMap;

/// A law of the quaternion (and rotation-matrix) algebra.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Law {
    /// `(p q)* = q* p*`.
    ConjProduct,
    /// `(p + q)* = p* + q*`.
    ConjSum,
    /// `(a q)* = a q*` for a scalar `a`.
    ConjScalar,
    /// `(q*)* = q`.
    ConjConj,
    /// `v* = -v` for a vector (a pure quaternion).
    ConjVector,
    /// `q q* = q* q = |q|²`.
    NormConj,
    /// `v v = -|v|²` for a vector.
    VectorSquare,
    /// `|p q|² = |p|² |q|²`.
    NormSquaredProduct,
    /// `|p q| = |p| |q|`.
    NormProduct,
    /// `|q*| = |q|`.
    NormConjugate,
    /// `(p q)⁻¹ = q⁻¹ p⁻¹`.
    InverseProduct,
    /// `q⁻¹ = q*/|q|²` (and `v⁻¹ = -v/|v|²`).
    InverseConj,
    /// `matrix(p q) = matrix(p) matrix(q)` for unit quaternions.
    MatrixProduct,
    /// `matrix(q*) = matrix(q)ᵀ`.
    MatrixConj,
    /// `matrix(-q) = matrix(q)`.
    MatrixNeg,
    /// `matrix(q)ᵀ matrix(q) = matrix(q) matrix(q)ᵀ = I` for a unit quaternion.
    Orthogonal,
    /// `(M N)ᵀ = Nᵀ Mᵀ`.
    TransposeProduct,
    /// `a q = q a` for a scalar `a`.
    ScalarsCommute,
    /// `|q| = 1` in force: `q q* = 1`, `q⁻¹ = q*`.
    Unit,
}

impl Law {
    /// Every law, in the order the reports list them.
    pub const ALL: [Law; 19] = [
        Law::ConjProduct,
        Law::ConjSum,
        Law::ConjScalar,
        Law::ConjConj,
        Law::ConjVector,
        Law::NormConj,
        Law::VectorSquare,
        Law::NormSquaredProduct,
        Law::NormProduct,
        Law::NormConjugate,
        Law::InverseProduct,
        Law::InverseConj,
        Law::MatrixProduct,
        Law::MatrixConj,
        Law::MatrixNeg,
        Law::Orthogonal,
        Law::TransposeProduct,
        Law::ScalarsCommute,
        Law::Unit,
    ];

    /// The law in words, as the reports name it.
    pub fn name(self) -> &'static str {
        match self {
            Law::ConjProduct => "conjugation reverses products",
            Law::ConjSum => "the conjugate of a sum is the sum of the conjugates",
            Law::ConjScalar => {
                "the conjugate of a scalar multiple is the multiple of the conjugate"
            }
            Law::ConjConj => "the conjugate of a conjugate is the quaternion",
            Law::ConjVector => "the conjugate of a vector is its negative",
            Law::NormConj => "q q* = q* q = |q|²",
            Law::VectorSquare => "v v = -|v|² for a vector",
            Law::NormSquaredProduct => "|p q|² = |p|² |q|²",
            Law::NormProduct => "|p q| = |p| |q|",
            Law::NormConjugate => "|q*| = |q|",
            Law::InverseProduct => "the inverse of a product reverses it",
            Law::InverseConj => "q⁻¹ = q*/|q|²",
            Law::MatrixProduct => "matrix(p q) = matrix(p) matrix(q) for unit quaternions",
            Law::MatrixConj => "matrix(q*) = matrix(q)ᵀ",
            Law::MatrixNeg => "matrix(-q) = matrix(q)",
            Law::Orthogonal => "matrix(q)ᵀ matrix(q) = I for a unit quaternion",
            Law::TransposeProduct => "transposition reverses products",
            Law::ScalarsCommute => "scalars commute",
            Law::Unit => "the unit constraints in force",
        }
    }

    /// The law as a quatlab file over free symbols: every claim in it is the law (or one of
    /// its forms), and the engine verifies each by expansion.
    pub fn proof(self) -> &'static str {
        match self {
            Law::ConjProduct => "quaternion p, q\nclaim (p q)* = q* p*\n",
            Law::ConjSum => "quaternion p, q\nclaim (p + q)* = p* + q*\nclaim (p - q)* = p* - q*\n",
            Law::ConjScalar => "scalar a\nquaternion q\nclaim (a q)* = a q*\nclaim (a)* = a\n",
            Law::ConjConj => "quaternion q\nclaim (q*)* = q\n",
            Law::ConjVector => "vector v\nclaim v* = -v\n",
            Law::NormConj => "quaternion q\nclaim q q* = |q|²\nclaim q* q = |q|²\n",
            Law::VectorSquare => "vector v\nclaim v v = -|v|²\n",
            Law::NormSquaredProduct => {
                "quaternion p, q\nscalar a\nclaim |p q|² = |p|² |q|²\nclaim |a q|² = a² |q|²\n"
            }
            Law::NormProduct => "quaternion p, q\nclaim |p q| = |p| |q|\n",
            Law::NormConjugate => "quaternion q\nclaim |q*| = |q|\nclaim |q*|² = |q|²\n",
            Law::InverseProduct => "quaternion p, q\nclaim (p q)⁻¹ = q⁻¹ p⁻¹\n",
            Law::InverseConj => {
                "quaternion q\nvector v\nclaim q⁻¹ = q*/|q|²\nclaim inverse(q) = q*/|q|²\nclaim v⁻¹ = -v/|v|²\n"
            }
            Law::MatrixProduct => {
                "quaternion p, q\nassume |p| = 1\nassume |q| = 1\nclaim matrix(p q) = matrix(p) matrix(q)\n"
            }
            Law::MatrixConj => "quaternion q\nclaim matrix(q*) = matrix(q)^T\n",
            Law::MatrixNeg => "quaternion q\nclaim matrix(-q) = matrix(q)\n",
            Law::Orthogonal => {
                "quaternion q\nassume |q| = 1\nclaim matrix(q)^T matrix(q) = I\nclaim matrix(q) matrix(q)^T = I\n"
            }
            Law::TransposeProduct => "quaternion p, q\nclaim (matrix(p) matrix(q))^T = matrix(q)^T matrix(p)^T\n",
            Law::ScalarsCommute => "scalar a\nquaternion q\nvector v\nclaim a q = q a\nclaim a v = v a\n",
            Law::Unit => {
                "quaternion q\nvector u\nassume |q| = 1\nassume |u| = 1\nclaim |q| = 1\nclaim |q|² = 1\nclaim q q* = 1\nclaim q⁻¹ = q*\nclaim |u| = 1\n"
            }
        }
    }
}

/// How often each law was applied.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Tally(pub BTreeMap<Law, u64>);

impl Tally {
    /// Counts `n` applications of `law`.
    pub fn add(&mut self, law: Law, n: u64) {
        if n > 0 {
            *self.0.entry(law).or_insert(0) += n;
        }
    }
}
