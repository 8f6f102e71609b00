//! Three-vectors over any [`Scalar`].

use crate::scalar::Scalar;
use std::ops::{Add, Neg, Sub};

/// A 3-vector `(x, y, z)`.
///
/// The struct has no invariant, so its fields are public; each `impl` states the least it needs.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Default)]
pub struct Vec3<T> {
    /// The first component.
    pub x: T,
    /// The second component.
    pub y: T,
    /// The third component.
    pub z: T,
}

impl<T> Vec3<T> {
    /// The vector `(x, y, z)`.
    pub const fn new(x: T, y: T, z: T) -> Self {
        Vec3 { x, y, z }
    }

    /// Applies `f` to each component, for example to take the `f64` image of an exact vector.
    pub fn map<U>(&self, mut f: impl FnMut(&T) -> U) -> Vec3<U> {
        Vec3::new(f(&self.x), f(&self.y), f(&self.z))
    }

    /// The components as an array `[x, y, z]`.
    pub fn to_array(&self) -> [T; 3]
    where
        T: Clone,
    {
        [self.x.clone(), self.y.clone(), self.z.clone()]
    }
}

impl<T: Scalar> Vec3<T> {
    /// The zero vector.
    pub fn zero() -> Self {
        Vec3::new(T::zero(), T::zero(), T::zero())
    }

    /// The scalar multiple `t v`.
    pub fn scale(&self, t: &T) -> Self {
        self.map(|c| t.clone() * c.clone())
    }

    /// The dot product `a · b = a_x b_x + a_y b_y + a_z b_z`.
    pub fn dot(&self, b: &Self) -> T {
        self.x.clone() * b.x.clone() + self.y.clone() * b.y.clone() + self.z.clone() * b.z.clone()
    }

    /// The cross product
    /// `a × b = (a_y b_z - a_z b_y, a_z b_x - a_x b_z, a_x b_y - a_y b_x)`, as on the lecture's
    /// determinant slide.
    pub fn cross(&self, b: &Self) -> Self {
        let a = self;
        Vec3::new(
            a.y.clone() * b.z.clone() - a.z.clone() * b.y.clone(),
            a.z.clone() * b.x.clone() - a.x.clone() * b.z.clone(),
            a.x.clone() * b.y.clone() - a.y.clone() * b.x.clone(),
        )
    }

    /// The squared norm `v · v`, a polynomial in the components.
    pub fn norm2(&self) -> T {
        self.dot(self)
    }

    /// The norm `√(v · v)`.
    pub fn norm(&self) -> T {
        self.norm2().sqrt()
    }
}

// The sum is taken componentwise: `a + b = (a_x + b_x, a_y + b_y, a_z + b_z)`.
impl<T: Scalar> Add for Vec3<T> {
    type Output = Vec3<T>;
    fn add(self, b: Vec3<T>) -> Vec3<T> {
        Vec3::new(self.x + b.x, self.y + b.y, self.z + b.z)
    }
}

// The difference is taken componentwise: `a - b = (a_x - b_x, a_y - b_y, a_z - b_z)`.
impl<T: Scalar> Sub for Vec3<T> {
    type Output = Vec3<T>;
    fn sub(self, b: Vec3<T>) -> Vec3<T> {
        Vec3::new(self.x - b.x, self.y - b.y, self.z - b.z)
    }
}

// The negation is taken componentwise: `-a = (-a_x, -a_y, -a_z)`.
impl<T: Scalar> Neg for Vec3<T> {
    type Output = Vec3<T>;
    fn neg(self) -> Vec3<T> {
        Vec3::new(-self.x, -self.y, -self.z)
    }
}

// The borrowed forms `&a + &b`, `&a - &b` and `-&a` forward to the by-value impls above.
macro_rules! forward_ref_binop {
    ($imp:ident, $method:ident, $ty:ident) => {
        impl<'a, T: Scalar> $imp<&'a $ty<T>> for &'a $ty<T> {
            type Output = $ty<T>;
            fn $method(self, other: &'a $ty<T>) -> $ty<T> {
                $imp::$method(self.clone(), other.clone())
            }
        }
    };
}
pub(crate) use forward_ref_binop;

forward_ref_binop!(Add, add, Vec3);
forward_ref_binop!(Sub, sub, Vec3);

impl<T: Scalar> Neg for &Vec3<T> {
    type Output = Vec3<T>;
    fn neg(self) -> Vec3<T> {
        -self.clone()
    }
}
