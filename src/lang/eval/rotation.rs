//! A declared `rotation R`: the matrix of a hidden unit quaternion whose components are the
//! generators `R·x, R·y, R·z, R·w` (`Env::components`), unit-constrained by the checker in
//! every section. Every rotation of SO(3) is the matrix of a unit quaternion, so every point of
//! the assumption set is a genuine rotation matrix, half turns included (`q` and `-q` give the
//! same matrix: the double cover is invisible in `R`).

use super::{err, Domain, ErrorKind, EvalError, Evaluator, Value};
use crate::geom::{self, Quat};
use crate::lang::diag::Span;

impl<D: Domain> Evaluator<'_, D> {
    /// The value of the declared rotation `n`.
    pub(super) fn rotation(&mut self, n: &str, span: Span) -> Result<Value<D::S>, EvalError> {
        if self.env.subst(n, &self.blocked).is_some() {
            return Err(err(
                span,
                ErrorKind::Type,
                format!("`{n}` is a declared rotation, which a substitution cannot replace; declare a matrix (or use a `let`) for a given matrix"),
            ));
        }
        let group = self.env.components(n);
        let mut c = Vec::with_capacity(4);
        for g in &group {
            c.push(
                self.dom
                    .component(g, &|| group.clone())
                    .map_err(|e| e.at(span))?,
            );
        }
        let mut it = c.into_iter();
        let (Some(x), Some(y), Some(z), Some(w)) = (it.next(), it.next(), it.next(), it.next())
        else {
            return Err(err(
                span,
                ErrorKind::Type,
                "a rotation has four hidden components",
            ));
        };
        Ok(Value::Matrix(geom::matrix(&Quat::new(x, y, z, w))))
    }
}
