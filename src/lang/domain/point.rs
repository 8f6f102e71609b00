//! The point domain: exact evaluation at one rational point of the assumption set, without
//! normal forms, so a false claim is refuted before it is expanded.

use super::{trig_of, ExactDomain, F64Domain};
use crate::exact::coeff::Q;
use crate::exact::ctx::{split_scaled_angle, Ctx, ExactError};
use crate::exact::ex::Ex;
use crate::geom::{self, GeomError, Mat, Quat};
use crate::lang::eval::{AngleVal, Domain, DomainError, Value};
use crate::scalar::Scalar;
use num_traits::Zero;
use std::collections::HashMap;
use std::rc::Rc;

/// Why π and degrees cannot be used as plain numbers in exact arithmetic.
const ANGLE_AS_NUMBER: &str =
    "π and degrees are not evaluated as plain numbers at rational sample points";

/// Exact evaluation at one rational point of the assumption set, without normal forms: every
/// free component takes a small rational, each unit-constrained group a rational point of its
/// sphere, each angle base a rational point of the circle. Values are plain numbers (numeric
/// radicals live in a scratch context), so a false claim is refuted without expanding it.
pub struct PointDomain {
    /// The scratch context numeric radicals live in.
    pub ctx: Rc<Ctx>,
    /// The base denominator of each angle.
    pub dens: HashMap<String, u32>,
    /// The component groups under a unit constraint.
    pub units: Vec<Vec<String>>,
    /// Which point.
    pub sample: u64,
    /// The value given to each component (and angle used as a number), by name.
    pub values: HashMap<String, Q>,
    /// The cosine and sine given to each angle base `(angle, den)`.
    pub bases: HashMap<(String, u32), (Q, Q)>,
    /// The names in the order they were given values, for display.
    pub order: Vec<String>,
    /// Whether an angle used as a number takes a value of its own (figures), independent of its
    /// base's point on the circle; refutations set it off, since such a point is no real angle.
    pub angle_numbers: bool,
}

impl PointDomain {
    /// The point `sample` for a statement with base denominators `dens` and unit groups `units`.
    pub fn new(dens: HashMap<String, u32>, units: Vec<Vec<String>>, sample: u64) -> Self {
        PointDomain {
            ctx: Rc::new(Ctx::new()),
            dens,
            units,
            sample,
            values: HashMap::new(),
            bases: HashMap::new(),
            order: Vec::new(),
            angle_numbers: true,
        }
    }

    /// A generator of small values that depends on the sample and on `key` only, so that a
    /// symbol's value does not depend on the order in which symbols are met.
    fn rng(&self, key: &str) -> crate::exact::point::Rng {
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for b in key.bytes() {
            h = (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
        }
        crate::exact::point::Rng::new(h ^ self.sample.wrapping_mul(0x9E37_79B9_7F4A_7C15))
    }

    fn spread(&self) -> i64 {
        2 + (self.sample as i64) / 3
    }

    fn value_of(&mut self, name: &str) -> Q {
        if let Some(q) = self.values.get(name) {
            return q.clone();
        }
        if let Some(group) = self
            .units
            .iter()
            .find(|g| g.iter().any(|c| c == name))
            .cloned()
        {
            // Inverse stereographic projection of a rational point: every rational point of
            // the sphere, and only such points.
            let mut rng = self.rng(&group.join(","));
            let spread = self.spread();
            let a: Vec<Q> = (1..group.len())
                .map(|_| rng.small_rational(spread))
                .collect();
            let mut s2 = Q::ZERO;
            for x in &a {
                s2 = s2.add(&x.mul(x));
            }
            let d = Q::ONE.add(&s2);
            for (k, c) in group.iter().enumerate() {
                let v = match a.get(k) {
                    Some(x) => Q::int(2).mul(x).div(&d).unwrap_or(Q::ZERO),
                    None => Q::ONE.sub(&s2).div(&d).unwrap_or(Q::ZERO),
                };
                self.values.insert(c.clone(), v);
                self.order.push(c.clone());
            }
            return self.values.get(name).cloned().unwrap_or(Q::ZERO);
        }
        let spread = self.spread();
        let q = self.rng(name).small_rational(spread);
        self.values.insert(name.to_string(), q.clone());
        self.order.push(name.to_string());
        q
    }

    fn base_of(&mut self, angle: &str, den: u32) -> (Q, Q) {
        let key = (angle.to_string(), den);
        if let Some(b) = self.bases.get(&key) {
            return b.clone();
        }
        let spread = self.spread();
        let mut rng = self.rng(&format!("{angle}/{den}"));
        let mut t = rng.small_rational(spread);
        while t.mul(&t).is_one() {
            t = rng.small_rational(spread);
        }
        let t2 = t.mul(&t);
        let d = Q::ONE.add(&t2);
        let c = Q::ONE.sub(&t2).div(&d).unwrap_or(Q::ONE);
        let s = Q::int(2).mul(&t).div(&d).unwrap_or(Q::ZERO);
        self.bases.insert(key, (c.clone(), s.clone()));
        self.order
            .push(crate::exact::ctx::base_name("cos", angle, den));
        (c, s)
    }

    /// The readable assignments of the point, in the order the symbols were met.
    pub fn shown(&self) -> Vec<(String, String)> {
        let mut out = Vec::new();
        for n in &self.order {
            if let Some(q) = self.values.get(n) {
                out.push((n.clone(), q.to_string()));
                continue;
            }
            for ((angle, den), (c, s)) in &self.bases {
                if crate::exact::ctx::base_name("cos", angle, *den) == *n {
                    out.push((n.clone(), c.to_string()));
                    out.push((
                        crate::exact::ctx::base_name("sin", angle, *den),
                        s.to_string(),
                    ));
                }
            }
        }
        out
    }

    /// The `f64` domain at the same point.
    pub fn f64_domain(&self) -> F64Domain {
        let to = |q: &Q| crate::num::rational_to_f64(&q.to_big());
        let values = self
            .values
            .iter()
            .map(|(k, q)| (k.clone(), to(q)))
            .collect();
        let angles = self
            .bases
            .iter()
            .map(|((a, d), (c, s))| ((a.clone(), *d), to(s).atan2(to(c)) * f64::from(*d)))
            .collect();
        F64Domain::new(values, angles, self.dens.clone())
    }
}

impl Domain for PointDomain {
    type S = Ex;

    fn component(
        &mut self,
        name: &str,
        _group: &dyn Fn() -> Vec<String>,
    ) -> Result<Ex, DomainError> {
        Ok(Ex::rational(self.value_of(name)))
    }

    fn trig(&mut self, a: &AngleVal) -> Result<(Ex, Ex), DomainError> {
        let (a, extra) = super::inverse::split(a);
        let a = &a;
        if !extra.is_empty() {
            return Err(DomainError::Unsupported(
                "an inverse trigonometric function whose value is not a rational number of degrees is not evaluated at rational points",
            ));
        }
        // t·θ is not independent of t and θ at a point: left to the normal forms.
        if a.terms.keys().any(|k| split_scaled_angle(k).is_some()) {
            return Err(DomainError::Unsupported(
                "an angle scaled by a scalar is not evaluated at rational points",
            ));
        }
        let ctx = self.ctx.clone();
        let dens = self.dens.clone();
        trig_of(a, &dens, &ctx, &mut |name, d| {
            let (c, s) = self.base_of(name, d);
            Ok((Ex::rational(c), Ex::rational(s)))
        })
    }

    fn inverse_angle(
        &mut self,
        cos: &Ex,
        sin: &Ex,
        _f: crate::lang::eval::Inverse,
    ) -> Result<AngleVal, DomainError> {
        super::inverse::inverse_at_point(&self.ctx, cos, sin)
    }

    fn angle_scalar(&mut self, a: &AngleVal) -> Result<Ex, DomainError> {
        let a = &super::inverse::fold_exact(a);
        if a.terms
            .keys()
            .any(|k| crate::exact::inverse::is_inverse_name(k))
        {
            return Err(DomainError::Unsupported(
                "angles used as numbers are not evaluated at rational points",
            ));
        }
        // A rational value of θ beside a rational point of its base's circle is no real angle,
        // so such a point is no witness: for refutations, angles used as numbers are left to
        // the normal forms, whose witnesses put angles at rational numbers of degrees.
        if !self.angle_numbers {
            return Err(DomainError::Unsupported(
                "angles used as numbers are not evaluated at rational points",
            ));
        }
        if !a.pi.is_zero() || a.terms.keys().any(|k| split_scaled_angle(k).is_some()) {
            return Err(DomainError::Angle(ANGLE_AS_NUMBER.into()));
        }
        let mut acc = Ex::zero();
        for (name, c) in &a.terms {
            let v = self.value_of(name);
            acc = acc + Ex::rational(Q::from_big(c.clone())) * Ex::rational(v);
        }
        Ok(acc)
    }

    fn failure(&self, x: &Ex) -> Option<ExactError> {
        x.err().cloned()
    }

    fn slerp(
        &mut self,
        q0: &Quat<Ex>,
        q1: &Quat<Ex>,
        t: &Ex,
        shortest: bool,
    ) -> Result<Quat<Ex>, DomainError> {
        let mut exact = ExactDomain::new(self.ctx.clone(), self.dens.clone());
        exact.slerp(q0, q1, t, shortest)
    }

    fn robust(&mut self, m: &Mat<Ex>) -> Result<Value<Ex>, GeomError> {
        geom::quat_from_matrix_robust(m).map(Value::Quat)
    }
}
