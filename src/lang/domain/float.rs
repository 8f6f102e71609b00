//! The `f64` domain: values at a point, for the `f64` column beside each verdict (they decide
//! nothing).

use crate::exact::ctx::{split_scaled_angle, Ctx, ExactError, PI_NAME};
use crate::exact::point::Point;
use crate::geom::{self, Mat, Quat};
use crate::lang::eval::{AngleVal, DiffMode, DiffVar, Domain, DomainError};
use num_traits::ToPrimitive;
use std::collections::HashMap;

/// `f64` evaluation at a point.
#[derive(Clone)]
pub struct F64Domain {
    /// Component values by generator name.
    pub values: HashMap<String, f64>,
    /// Each angle's value in radians, consistent with its exact cosine and sine at the point.
    pub angles: HashMap<(String, u32), f64>,
    /// The base denominator of each angle in the statement being evaluated.
    pub dens: HashMap<String, u32>,
    /// Whether a symbol or angle without a value at the point was read (and taken as zero).
    missing: std::cell::Cell<bool>,
}

impl F64Domain {
    /// The domain with these values of the symbols and the angles (in radians) and these base
    /// denominators.
    pub fn new(
        values: HashMap<String, f64>,
        angles: HashMap<(String, u32), f64>,
        dens: HashMap<String, u32>,
    ) -> F64Domain {
        F64Domain {
            values,
            angles,
            dens,
            missing: std::cell::Cell::new(false),
        }
    }

    /// The domain at an exact point of `ctx`.
    pub fn at(ctx: &Ctx, pt: &Point) -> F64Domain {
        // The point's images live in its own scratch context when it has one.
        let ctx: &Ctx = pt.ctx.as_deref().unwrap_or(ctx);
        let mut values = HashMap::new();
        for (i, g) in ctx.gens().iter().enumerate() {
            if let Some(p) = pt.images.get(&(i as u32)) {
                let x = ctx.to_f64(p);
                // An angle in radians at a point in degrees is a multiple of π: its value is
                // the angle's, in `angles`.
                if x.is_finite() || !matches!(g.kind, crate::exact::ctx::GenKind::AngleValue { .. })
                {
                    values.insert(g.name.clone(), x);
                }
            }
        }
        F64Domain::new(values, pt.angles.clone(), HashMap::new())
    }

    /// Whether some symbol or angle read so far has no value at the point (zero was used).
    pub fn read_a_missing_value(&self) -> bool {
        self.missing.get()
    }
}

impl F64Domain {
    /// The value in radians of the angle `name` at the point: a declared angle's from its base,
    /// `t·θ` as the product of `t` and `θ` (so that the central differences of the `f64`
    /// column move it with `t`), π itself.
    fn angle_f64(&self, name: &str) -> f64 {
        if name == PI_NAME {
            return std::f64::consts::PI;
        }
        if let Some((t, th)) = split_scaled_angle(name) {
            let tv = self.values.get(t).copied().unwrap_or(0.0);
            return tv * self.angle_f64(th);
        }
        let d = self.dens.get(name).copied().unwrap_or(1);
        self.angles
            .get(&(name.to_string(), d))
            .copied()
            .or_else(|| {
                self.angles
                    .iter()
                    .find(|((n, _), _)| n == name)
                    .map(|(_, v)| *v)
            })
            .or_else(|| self.values.get(name).copied())
            .unwrap_or_else(|| {
                self.missing.set(true);
                0.0
            })
    }
}

impl Domain for F64Domain {
    type S = f64;

    fn diff_mode(&self) -> DiffMode {
        DiffMode::Numeric
    }

    fn var_value(&self, var: &DiffVar) -> Option<f64> {
        if var.angle {
            let d = self.dens.get(&var.name).copied().unwrap_or(1);
            self.angles
                .get(&(var.name.clone(), d))
                .or_else(|| self.values.get(&var.name))
                .or_else(|| {
                    self.angles
                        .iter()
                        .find(|((n, _), _)| *n == var.name)
                        .map(|(_, v)| v)
                })
                .copied()
        } else {
            self.values.get(&var.name).copied()
        }
    }

    fn set_var_value(&mut self, var: &DiffVar, v: f64) {
        if var.angle {
            let d = self.dens.get(&var.name).copied().unwrap_or(1);
            for ((a, _), x) in self.angles.iter_mut() {
                if *a == var.name {
                    *x = v;
                }
            }
            self.angles.insert((var.name.clone(), d), v);
        }
        self.values.insert(var.name.clone(), v);
    }

    fn rank(&mut self, m: &Mat<f64>) -> Result<f64, DomainError> {
        let (r, c) = m.shape();
        let a = nalgebra::DMatrix::from_row_slice(r, c, m.entries());
        let scale = m.entries().iter().fold(1.0f64, |acc, x| acc.max(x.abs()));
        Ok(a.rank(1e-9 * scale) as f64)
    }

    fn component(
        &mut self,
        name: &str,
        _group: &dyn Fn() -> Vec<String>,
    ) -> Result<f64, DomainError> {
        // A symbol the exact evaluation never created has no value at the point: it does not
        // occur in the exact values, so any value serves; zero is used.
        Ok(self.values.get(name).copied().unwrap_or_else(|| {
            self.missing.set(true);
            0.0
        }))
    }

    fn inverse_angle(
        &mut self,
        cos: &f64,
        sin: &f64,
        _f: crate::lang::eval::Inverse,
    ) -> Result<AngleVal, DomainError> {
        Ok(super::inverse::inverse_f64(*cos, *sin))
    }

    fn approximate(&self) -> bool {
        true
    }

    fn trig(&mut self, a: &AngleVal) -> Result<(f64, f64), DomainError> {
        let a = &super::inverse::fold_exact(a);
        let mut v = a.pi.to_f64().unwrap_or(f64::NAN) * std::f64::consts::PI;
        for (name, c) in &a.terms {
            v += c.to_f64().unwrap_or(f64::NAN) * self.angle_f64(name);
        }
        Ok((v.cos(), v.sin()))
    }

    fn angle_scalar(&mut self, a: &AngleVal) -> Result<f64, DomainError> {
        let a = &super::inverse::fold_exact(a);
        let mut v = a.pi.to_f64().unwrap_or(f64::NAN) * std::f64::consts::PI;
        for (name, c) in &a.terms {
            let x = match split_scaled_angle(name) {
                Some(_) => self.angle_f64(name),
                None => self
                    .values
                    .get(name)
                    .copied()
                    .unwrap_or_else(|| self.angle_f64(name)),
            };
            v += c.to_f64().unwrap_or(f64::NAN) * x;
        }
        Ok(v)
    }

    fn failure(&self, _x: &f64) -> Option<ExactError> {
        None
    }

    fn slerp(
        &mut self,
        q0: &Quat<f64>,
        q1: &Quat<f64>,
        t: &f64,
        shortest: bool,
    ) -> Result<Quat<f64>, DomainError> {
        Ok(if shortest {
            geom::slerp_shortest_f64(q0, q1, *t)
        } else {
            geom::slerp_f64(q0, q1, *t)
        })
    }
}
