//! Euler angles in every convention: the 12 axis sequences (6 Tait–Bryan, 6 proper), intrinsic
//! (upper case, about the moving axes) and extrinsic (lower case, about the fixed axes, the first
//! angle applied first), as `scipy.spatial.transform.Rotation.from_euler` reads them.
//!
//! In the column-vector convention of `R_x`, `R_y`, `R_z`:
//!
//! - intrinsic `"IJK"` with angles `(a, b, c)` is `R_i(a) R_j(b) R_k(c)`;
//! - extrinsic `"ijk"` with angles `(a, b, c)` is `R_k(c) R_j(b) R_i(a)`,
//!
//! so intrinsic `"XYZ"` at `(a, b, c)` is extrinsic `"zyx"` at `(c, b, a)`.
//!
//! Angles travel as their cosine and sine (`Angle`), so every formula is a polynomial or a
//! quotient in them and stays exact. [`to_euler`] takes scipy's ranges: the first and third angle
//! anywhere on the circle (their cosine and sine determine them), the middle angle in
//! `[-90°, 90°]` for Tait–Bryan sequences (`cos b ≥ 0`) and in `[0°, 180°]` for proper ones
//! (`sin b ≥ 0`): the principal square root chooses the branch. At gimbal lock it returns the
//! lost degree of freedom and the one-parameter family of solutions instead of angles.
//!
//! ```
//! use quatlab::geom::{euler, rot_x, rot_y, rot_z, Angle, EulerSeq};
//!
//! let seq = EulerSeq::parse("ZYX").unwrap();
//! let (a, b, c) = (0.3_f64, -0.2, 1.1);
//! let m = euler(seq, &[Angle::of(a), Angle::of(b), Angle::of(c)]);
//! let p = rot_z(a.cos(), a.sin()).mul(&rot_y(b.cos(), b.sin())).unwrap();
//! let p = p.mul(&rot_x(c.cos(), c.sin())).unwrap();
//! assert!(m.entries().iter().zip(p.entries()).all(|(x, y)| (x - y).abs() < 1e-15));
//! ```

use super::matrix::{rot_x, rot_y, rot_z, Mat};
use super::quat::Quat;
use crate::scalar::Scalar;
use std::fmt;

/// A coordinate axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Axis {
    /// The x axis.
    X,
    /// The y axis.
    Y,
    /// The z axis.
    Z,
}

impl Axis {
    /// `0`, `1`, `2` for x, y, z.
    pub fn index(self) -> usize {
        match self {
            Axis::X => 0,
            Axis::Y => 1,
            Axis::Z => 2,
        }
    }

    fn letter(self) -> char {
        match self {
            Axis::X => 'x',
            Axis::Y => 'y',
            Axis::Z => 'z',
        }
    }

    /// The axis that is neither `self` nor `other` (they must differ).
    fn third(self, other: Axis) -> Axis {
        match 3 - self.index() - other.index() {
            0 => Axis::X,
            1 => Axis::Y,
            _ => Axis::Z,
        }
    }

    /// The next axis in the cyclic order x → y → z → x.
    fn next(self) -> Axis {
        match self {
            Axis::X => Axis::Y,
            Axis::Y => Axis::Z,
            Axis::Z => Axis::X,
        }
    }
}

/// An Euler sequence: three axes, no two neighbours equal, intrinsic or extrinsic.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct EulerSeq {
    /// The axes in the order the angles are given.
    pub axes: [Axis; 3],
    /// Upper case: about the moving axes. Lower case: about the fixed axes.
    pub intrinsic: bool,
}

impl fmt::Display for EulerSeq {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for a in self.axes {
            let c = a.letter();
            let c = if self.intrinsic {
                c.to_ascii_uppercase()
            } else {
                c
            };
            write!(f, "{c}")?;
        }
        Ok(())
    }
}

/// Why a text is not an Euler sequence; its `Display` is the message for the user (lowercase,
/// no final period), each variant holding the text as written.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum EulerSeqError {
    /// Not three characters (`len` of them).
    Length {
        /// The text.
        text: String,
        /// Its number of characters.
        len: usize,
    },
    /// Upper and lower case mixed.
    MixedCase(String),
    /// A character that is not an axis.
    UnknownAxis {
        /// The text.
        text: String,
        /// The character, in lower case.
        axis: char,
    },
    /// Two neighbouring axes equal.
    RepeatedAxis(String),
}

impl fmt::Display for EulerSeqError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EulerSeqError::Length { text, len } => write!(
                f,
                "an Euler sequence has three axes, such as \"zyx\" or \"ZXZ\", not {len} character{} \"{text}\"",
                if *len == 1 { "" } else { "s" }
            ),
            EulerSeqError::MixedCase(s) => write!(
                f,
                "the Euler sequence \"{s}\" mixes cases: all upper case is intrinsic (about the moving axes), all lower case extrinsic (about the fixed axes)"
            ),
            EulerSeqError::UnknownAxis { text, axis } => write!(
                f,
                "the Euler sequence \"{text}\" has the axis `{axis}`: the axes are x, y and z"
            ),
            EulerSeqError::RepeatedAxis(s) => write!(
                f,
                "the Euler sequence \"{s}\" turns twice in a row about the same axis: no two neighbouring axes may be equal"
            ),
        }
    }
}

impl std::error::Error for EulerSeqError {}

/// The message, for diagnostics.
impl From<EulerSeqError> for String {
    fn from(e: EulerSeqError) -> String {
        e.to_string()
    }
}

impl EulerSeq {
    /// Reads a sequence such as `"zyx"` (extrinsic) or `"ZYX"` (intrinsic).
    pub fn parse(s: &str) -> Result<EulerSeq, EulerSeqError> {
        let chars: Vec<char> = s.chars().collect();
        if chars.len() != 3 {
            return Err(EulerSeqError::Length {
                text: s.to_string(),
                len: chars.len(),
            });
        }
        let upper = chars.iter().all(|c| c.is_ascii_uppercase());
        let lower = chars.iter().all(|c| c.is_ascii_lowercase());
        if !upper && !lower {
            return Err(EulerSeqError::MixedCase(s.to_string()));
        }
        let mut axes = [Axis::X; 3];
        for (slot, c) in axes.iter_mut().zip(&chars) {
            *slot = match c.to_ascii_lowercase() {
                'x' => Axis::X,
                'y' => Axis::Y,
                'z' => Axis::Z,
                other => {
                    return Err(EulerSeqError::UnknownAxis {
                        text: s.to_string(),
                        axis: other,
                    })
                }
            };
        }
        if axes[0] == axes[1] || axes[1] == axes[2] {
            return Err(EulerSeqError::RepeatedAxis(s.to_string()));
        }
        Ok(EulerSeq {
            axes,
            intrinsic: upper,
        })
    }

    /// Every sequence: the 6 Tait–Bryan and 6 proper ones, extrinsic then intrinsic.
    pub fn all() -> Vec<EulerSeq> {
        let mut out = Vec::with_capacity(24);
        for intrinsic in [false, true] {
            for a in [Axis::X, Axis::Y, Axis::Z] {
                for b in [Axis::X, Axis::Y, Axis::Z] {
                    for c in [Axis::X, Axis::Y, Axis::Z] {
                        if a != b && b != c {
                            out.push(EulerSeq {
                                axes: [a, b, c],
                                intrinsic,
                            });
                        }
                    }
                }
            }
        }
        out
    }

    /// Whether the first and last axes agree (`zxz`): a proper Euler sequence.
    pub fn is_proper(self) -> bool {
        self.axes[0] == self.axes[2]
    }

    /// The same rotations read about the other frame: intrinsic `"XYZ"` at `(a, b, c)` is
    /// extrinsic `"zyx"` at `(c, b, a)`.
    pub fn reversed(self) -> EulerSeq {
        EulerSeq {
            axes: [self.axes[2], self.axes[1], self.axes[0]],
            intrinsic: !self.intrinsic,
        }
    }

    /// The sequence with the same axes in the other frame (`"ZYX"` ↔ `"zyx"`).
    pub fn other_frame(self) -> EulerSeq {
        EulerSeq {
            intrinsic: !self.intrinsic,
            ..self
        }
    }
}

/// An angle given by its cosine and sine.
#[derive(Clone, Debug, PartialEq)]
pub struct Angle<T> {
    /// `cos θ`.
    pub cos: T,
    /// `sin θ`.
    pub sin: T,
}

impl Angle<f64> {
    /// The angle of `theta` radians.
    pub fn of(theta: f64) -> Angle<f64> {
        Angle {
            cos: theta.cos(),
            sin: theta.sin(),
        }
    }

    /// The angle in radians, in `(-π, π]`.
    pub fn radians(&self) -> f64 {
        self.sin.atan2(self.cos)
    }
}

/// The rotation by `θ` about `axis`, column-vector convention.
pub fn rot_axis<T: Scalar>(axis: Axis, t: &Angle<T>) -> Mat<T> {
    let (c, s) = (t.cos.clone(), t.sin.clone());
    match axis {
        Axis::X => rot_x(c, s),
        Axis::Y => rot_y(c, s),
        Axis::Z => rot_z(c, s),
    }
}

/// The unit quaternion of the rotation about `axis` by the angle whose half has cosine and sine
/// `half`: `(sin(θ/2) e, cos(θ/2))`.
pub fn quat_axis<T: Scalar>(axis: Axis, half: &Angle<T>) -> Quat<T> {
    let (o, s) = (T::zero(), half.sin.clone());
    let w = half.cos.clone();
    match axis {
        Axis::X => Quat::new(s, o.clone(), o, w),
        Axis::Y => Quat::new(o.clone(), s, o, w),
        Axis::Z => Quat::new(o.clone(), o, s, w),
    }
}

/// Three 3×3 matrices multiplied in order. Always 3×3, so the products cannot fail; the
/// identity fallback is never reached.
fn mul3<T: Scalar>(a: &Mat<T>, b: &Mat<T>, c: &Mat<T>) -> Mat<T> {
    a.mul(b)
        .and_then(|ab| ab.mul(c))
        .unwrap_or_else(|_| rot_x(T::one(), T::zero()))
}

/// The rotation matrix of `seq` at the angles `t` (cosine and sine of each).
pub fn euler<T: Scalar>(seq: EulerSeq, t: &[Angle<T>; 3]) -> Mat<T> {
    let [a, b, c] = seq.axes;
    let (ra, rb, rc) = (rot_axis(a, &t[0]), rot_axis(b, &t[1]), rot_axis(c, &t[2]));
    if seq.intrinsic {
        mul3(&ra, &rb, &rc)
    } else {
        mul3(&rc, &rb, &ra)
    }
}

/// The unit quaternion of `seq` at the angles whose halves are `half` (cosine and sine of
/// `a/2`, `b/2`, `c/2`): the product of the three axis quaternions in the matrices' order.
pub fn euler_quat<T: Scalar>(seq: EulerSeq, half: &[Angle<T>; 3]) -> Quat<T> {
    let [a, b, c] = seq.axes;
    let (qa, qb, qc) = (
        quat_axis(a, &half[0]),
        quat_axis(b, &half[1]),
        quat_axis(c, &half[2]),
    );
    if seq.intrinsic {
        qa * qb * qc
    } else {
        qc * qb * qa
    }
}

/// A rotation at gimbal lock: the middle angle makes the first and third axes coincide, so
/// only their sum or difference is determined.
#[derive(Clone, Debug, PartialEq)]
pub struct GimbalLock<T> {
    /// The sequence.
    pub seq: EulerSeq,
    /// The middle angle: ±90° (Tait–Bryan) or 0°, 180° (proper).
    pub middle: Angle<T>,
    /// `true` when `a + c` is determined (and `a − c` free), `false` for `a − c`.
    pub sum: bool,
    /// The first angle of the solution whose third angle is 0 (scipy's choice); the family is
    /// `(first ∓ t, middle, t)` with `−` for a fixed sum.
    pub first: Angle<T>,
}

impl<T> GimbalLock<T> {
    /// The combination of the first and third angles that the matrix determines.
    pub fn fixed(&self) -> &'static str {
        if self.sum {
            "a + c"
        } else {
            "a − c"
        }
    }

    /// The combination that is free.
    pub fn free(&self) -> &'static str {
        if self.sum {
            "a − c"
        } else {
            "a + c"
        }
    }
}

/// Why [`to_euler`] has no angles.
#[derive(Clone, Debug, PartialEq)]
pub enum EulerError<T> {
    /// The argument is not 3×3.
    Shape((usize, usize)),
    /// The matrix is exactly not a rotation (`M Mᵀ ≠ I` or `det M ≠ 1` at some entry that is
    /// decided).
    NotRotation,
    /// Gimbal lock.
    GimbalLock(GimbalLock<T>),
}

/// `+1` for a cyclic order of three distinct axes (`xyz`, `yzx`, `zxy`), else `−1`.
fn parity(i: Axis, j: Axis) -> i64 {
    if i.next() == j {
        1
    } else {
        -1
    }
}

fn at<T: Scalar>(m: &Mat<T>, r: Axis, c: Axis) -> T {
    m.get(r.index() + 1, c.index() + 1)
        .cloned()
        .unwrap_or_else(T::zero)
}

/// The angle of a rotation `R_i(φ)` about `axis`: `cos φ = R_jj`, `sin φ = R_kj` with
/// `(i, j, k)` cyclic.
fn angle_about<T: Scalar>(axis: Axis, m: &Mat<T>) -> Angle<T> {
    let j = axis.next();
    let k = j.next();
    Angle {
        cos: at(m, j, j),
        sin: at(m, k, j),
    }
}

/// Whether `m` is clearly not a rotation: an entry of `M Mᵀ − I` or `det M − 1` that is decided
/// nonzero and at least `1e-9` in size (so `f64` rounding is not judged; symbolic entries, whose
/// size is unknown, are not judged either). A matrix that passes is still only a matrix: the
/// angles returned are compared exactly wherever they are used.
fn surely_not_rotation<T: Scalar>(m: &Mat<T>) -> bool {
    let Ok(p) = m.mul(&m.transpose()) else {
        return true;
    };
    for r in 1..=3 {
        for c in 1..=3 {
            let e = p.get(r, c).cloned().unwrap_or_else(T::zero);
            let d = if r == c { e - T::one() } else { e };
            if clearly_nonzero(&d) {
                return true;
            }
        }
    }
    match m.det() {
        Ok(d) => clearly_nonzero(&(d - T::one())),
        Err(_) => true,
    }
}

fn clearly_nonzero<T: Scalar>(d: &T) -> bool {
    d.zero_status() == Some(false) && d.to_f64().abs() > 1e-9
}

/// The Euler angles of the rotation matrix `m` in `seq`, in scipy's ranges (see the module
/// documentation), as cosine and sine of each angle.
pub fn to_euler<T: Scalar>(seq: EulerSeq, m: &Mat<T>) -> Result<[Angle<T>; 3], EulerError<T>> {
    if m.shape() != (3, 3) {
        return Err(EulerError::Shape(m.shape()));
    }
    if surely_not_rotation(m) {
        return Err(EulerError::NotRotation);
    }
    if !seq.intrinsic {
        // Extrinsic "ijk" at (a, b, c) is intrinsic "KJI" at (c, b, a).
        return match to_euler(seq.reversed(), m) {
            Ok([a, b, c]) => Ok([c, b, a]),
            Err(EulerError::GimbalLock(g)) => Err(EulerError::GimbalLock(GimbalLock {
                seq,
                // The extrinsic third angle is the intrinsic first: set it to zero and read the
                // first extrinsic angle from R_j(b)ᵀ M = R_i(a).
                first: angle_about(
                    seq.axes[0],
                    &rot_axis(seq.axes[1], &g.middle)
                        .transpose()
                        .mul(m)
                        .unwrap_or_else(|_| m.clone()),
                ),
                ..g
            })),
            Err(e) => Err(e),
        };
    }
    let [i, j, l] = seq.axes;
    let one = T::one();
    if seq.is_proper() {
        let k = i.third(j);
        let eps = T::from_int(parity(i, j));
        let cb = at(m, i, i);
        let sb = (one - cb.square()).sqrt();
        if sb.zero_status() == Some(true) {
            return Err(lock(seq, m, Angle { cos: cb, sin: sb }, None));
        }
        let c = Angle {
            cos: (eps.clone() * at(m, i, k)).div(sb.clone()),
            sin: at(m, i, j).div(sb.clone()),
        };
        let a = Angle {
            cos: (-(eps * at(m, k, i))).div(sb.clone()),
            sin: at(m, j, i).div(sb.clone()),
        };
        Ok([a, Angle { cos: cb, sin: sb }, c])
    } else {
        let e = parity(i, j);
        let eps = T::from_int(e);
        let sb = eps.clone() * at(m, i, l);
        let cb = (one - sb.square()).sqrt();
        if cb.zero_status() == Some(true) {
            return Err(lock(seq, m, Angle { cos: cb, sin: sb }, Some(e)));
        }
        let a = Angle {
            cos: at(m, l, l).div(cb.clone()),
            sin: (-(eps.clone() * at(m, j, l))).div(cb.clone()),
        };
        let c = Angle {
            cos: at(m, i, i).div(cb.clone()),
            sin: (-(eps * at(m, i, j))).div(cb.clone()),
        };
        Ok([a, Angle { cos: cb, sin: sb }, c])
    }
}

/// The gimbal lock of an intrinsic sequence at the middle angle `b`; `eps` is the parity of a
/// Tait–Bryan sequence (`None` for a proper one).
fn lock<T: Scalar>(seq: EulerSeq, m: &Mat<T>, b: Angle<T>, eps: Option<i64>) -> EulerError<T> {
    // R_i(a) R_j(b) R_k(c) with R_j(b) R_k(c) = R_{R_j(b) e_k}(c) R_j(b): at a Tait–Bryan lock
    // R_j(b) e_k = ε sin(b) e_i, at a proper one R_j(b) e_i = cos(b) e_i.
    let sign = match eps {
        Some(e) => T::from_int(e) * b.sin.clone(),
        None => b.cos.clone(),
    };
    let sum = sign.compare(&T::zero()) != Some(std::cmp::Ordering::Less);
    // Third angle 0: R_i(a) = M R_j(b)ᵀ.
    let r = m
        .mul(&rot_axis(seq.axes[1], &b).transpose())
        .unwrap_or_else(|_| m.clone());
    EulerError::GimbalLock(GimbalLock {
        seq,
        first: angle_about(seq.axes[0], &r),
        middle: b,
        sum,
    })
}

/// The Euler angles of a unit quaternion: [`to_euler`] of its matrix.
pub fn to_euler_quat<T: Scalar>(
    seq: EulerSeq,
    q: &Quat<T>,
) -> Result<[Angle<T>; 3], EulerError<T>> {
    if clearly_nonzero(&(q.norm2() - T::one())) {
        return Err(EulerError::NotRotation);
    }
    to_euler(seq, &super::extract::matrix(q))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sequence_that_does_not_parse_says_why() {
        let msg = |s: &str| EulerSeq::parse(s).map(|_| ()).unwrap_err().to_string();
        assert_eq!(
            msg("zy"),
            "an Euler sequence has three axes, such as \"zyx\" or \"ZXZ\", not 2 characters \"zy\""
        );
        assert_eq!(
            msg("z"),
            "an Euler sequence has three axes, such as \"zyx\" or \"ZXZ\", not 1 character \"z\""
        );
        assert_eq!(
            msg("zYx"),
            "the Euler sequence \"zYx\" mixes cases: all upper case is intrinsic (about the moving axes), all lower case extrinsic (about the fixed axes)"
        );
        assert_eq!(
            EulerSeq::parse("ZWX"),
            Err(EulerSeqError::UnknownAxis {
                text: "ZWX".into(),
                axis: 'w'
            })
        );
        assert_eq!(
            msg("ZWX"),
            "the Euler sequence \"ZWX\" has the axis `w`: the axes are x, y and z"
        );
        assert_eq!(
            msg("zzx"),
            "the Euler sequence \"zzx\" turns twice in a row about the same axis: no two neighbouring axes may be equal"
        );
        assert!(EulerSeq::parse("ZXZ").is_ok());
        // As a diagnostic's message.
        let m: String = EulerSeqError::RepeatedAxis("xxy".into()).into();
        assert_eq!(m, msg("xxy"));
    }
}
