//! The environment of an evaluation: declared symbols, `let` definitions and the
//! substitutions in force.

use super::ast::{DeclKind, Expr, Ident};
use std::collections::HashMap;

/// A function defined with `let f(x, y) = EXPR` (applied by `lang::user_fn`).
#[derive(Clone, Debug, PartialEq)]
pub struct UserFn {
    /// The parameters, in order.
    pub params: Vec<Ident>,
    /// The body, as written (its own calls expanded with the functions in force where it was
    /// defined; they are expanded again where it is used).
    pub body: Expr,
    /// The 1-based line of the definition.
    pub line: usize,
}

/// The symbols of a file and the substitutions in force.
#[derive(Clone, Debug, Default)]
pub struct Env {
    /// Declared symbols.
    pub decls: HashMap<String, DeclKind>,
    /// The order of declaration, for suggestions.
    pub order: Vec<String>,
    /// `let` definitions.
    pub lets: HashMap<String, Expr>,
    /// Substitutions in force, later ones first in priority.
    pub substs: Vec<(String, Expr)>,
    /// The bracket lists (by their spans) of declared angles only that are read as angle
    /// lists rather than vectors of numbers, because they are compared with an angle list.
    pub angle_lists: std::collections::HashSet<crate::lang::diag::Span>,
    /// Functions defined with `let f(x, y) = …` (see `lang::user_fn`).
    pub fns: HashMap<String, UserFn>,
}

impl Env {
    /// Declares a symbol.
    pub fn declare(&mut self, name: &str, kind: DeclKind) {
        if !self.decls.contains_key(name) {
            self.order.push(name.to_string());
        }
        self.decls.insert(name.to_string(), kind);
    }

    /// The components of a declared vector or quaternion.
    pub fn components(&self, base: &str) -> Vec<String> {
        match self.decls.get(base) {
            Some(DeclKind::Vector) => ["x", "y", "z"]
                .iter()
                .map(|c| format!("{base}_{c}"))
                .collect(),
            Some(DeclKind::Quaternion) => ["x", "y", "z", "w"]
                .iter()
                .map(|c| format!("{base}_{c}"))
                .collect(),
            // The hidden unit quaternion `(x, y, z, w)` whose matrix a declared rotation is;
            // `·` is an operator, so no name a user writes is one of these.
            Some(DeclKind::Rotation) => ["x", "y", "z", "w"]
                .iter()
                .map(|c| format!("{base}·{c}"))
                .collect(),
            Some(DeclKind::Matrix) => {
                let mut v = Vec::new();
                for r in 1..=3 {
                    for c in 1..=3 {
                        v.push(format!("{base}_{r}{c}"));
                    }
                }
                v
            }
            _ => vec![base.to_string()],
        }
    }

    pub(super) fn subst(&self, name: &str, blocked: &[String]) -> Option<&Expr> {
        self.substs
            .iter()
            .rev()
            .find(|(n, _)| n == name && !blocked.iter().any(|b| b == name))
            .map(|(_, e)| e)
    }

    /// Every name a user can write: declared symbols, their parts and `let` names.
    pub fn known_names(&self) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        for n in &self.order {
            out.push(n.clone());
            match self.decls.get(n) {
                Some(DeclKind::Vector) => out.extend(self.components(n)),
                Some(DeclKind::Quaternion) => {
                    out.extend(self.components(n));
                    out.push(format!("{n}_v"));
                }
                _ => {}
            }
        }
        out.extend(self.lets.keys().cloned());
        let mut fns: Vec<String> = self.fns.keys().cloned().collect();
        fns.sort_unstable();
        out.extend(fns);
        out
    }
}

/// Whether two substitution targets overlap: the same symbol, or one a part of the other
/// (`q` and `q_w`, `q_v` and `q_x`).
pub(crate) fn overlaps(a: &str, b: &str) -> bool {
    if a == b {
        return true;
    }
    let part = |p: &str, whole: &str| p.rsplit_once('_').is_some_and(|(base, _)| base == whole);
    if part(a, b) || part(b, a) {
        return true;
    }
    match (a.rsplit_once('_'), b.rsplit_once('_')) {
        (Some((ba, ca)), Some((bb, cb))) if ba == bb => {
            let in_v = |c: &str| matches!(c, "x" | "y" | "z");
            (ca == "v" && in_v(cb)) || (cb == "v" && in_v(ca))
        }
        _ => false,
    }
}
