//! Declared rotations (`rotation R`) in the checker: the hidden unit quaternion of each one is
//! unit-constrained in every section, and the reports show a rotation's nine entries `R_rc`
//! (a rotation matrix with rational entries) wherever a point would show that quaternion's
//! components, which never reach a report.

use super::scope::Checker;
use super::trace::{FloatPoint, Item, SideCondition, Verdict, WitnessMath};
use crate::lang::ast::DeclKind;
use num_rational::BigRational;
use std::str::FromStr;

impl Checker<'_> {
    /// Imposes the unit constraint of the declared rotation `name` in the current section.
    pub(super) fn constrain_rotation(&mut self, name: &str) {
        let group = self.env.components(name);
        if self.sec.units.iter().any(|(_, g)| *g == group) {
            return;
        }
        let mut vars = Vec::new();
        for g in &group {
            match self.sec.base.free(g) {
                Ok(v) => vars.push(v),
                Err(_) => return,
            }
        }
        if let Ok(true) = self.sec.base.impose_unit(&vars) {
            self.sec.units.push((format!("rotation {name}"), group));
        }
    }

    /// The declared rotations, in declaration order.
    fn rotation_names(&self) -> Vec<String> {
        self.env
            .order
            .iter()
            .filter(|n| self.env.decls.get(*n) == Some(&DeclKind::Rotation))
            .cloned()
            .collect()
    }

    /// Imposes the unit constraints of every declared rotation (at the start of a section).
    pub(super) fn constrain_rotations(&mut self) {
        let names = self.rotation_names();
        for n in names {
            self.constrain_rotation(&n);
        }
    }

    /// Rewrites every reported point: each rotation's hidden components become its entries.
    pub(super) fn show_rotations(&mut self) {
        let rotations = self.rotation_names();
        if rotations.is_empty() {
            return;
        }
        for item in &mut self.items {
            let Item::Step(tr) = item else { continue };
            if let Some(w) = &mut tr.witness {
                let point = entries_of(&rotations, &w.point);
                if point != w.point {
                    let math = WitnessMath::of(&point, &w.lhs, &w.rhs, &w.residual);
                    w.math.point = math.point;
                    w.point = point;
                }
            }
            let mut undecided: Option<String> = None;
            for c in &mut tr.side_conditions {
                let Some((cond, rest)) = entries_condition(&rotations, &c.text) else {
                    continue;
                };
                let branch = rest.is_some();
                let text = match rest {
                    Some(words) => format!("{cond}, {words}"),
                    None => cond.clone(),
                };
                *c = SideCondition::new(text, c.assumed);
                // Inside a branch of the robust extraction the component is the largest, so
                // never 0 on a rotation; anywhere else, some rotations break the condition.
                if !branch && !c.assumed && undecided.is_none() {
                    undecided = Some(cond);
                }
            }
            if let (Some(cond), Verdict::Verified) = (undecided, tr.verdict) {
                tr.verdict = Verdict::Error;
                tr.message = format!(
                    "this holds only where {cond}, and a declared rotation is every rotation: some rotations break it ({}), where the computation is undefined; the step is not decided for every rotation",
                    if cond.starts_with("1 + ") {
                        "the half turns, where 1 + trace = 0, as diag(1, -1, -1)"
                    } else {
                        "those where it is 0"
                    }
                ).into();
                tr.diagnostic = None;
            }
            // A certificate is a polynomial identity in the hidden components: say what they are.
            for r in &rotations {
                let hidden = format!("{r}·");
                if tr.message.contains(&hidden) {
                    tr.message.push_str(&format!(
                        " (where {r}·x, {r}·y, {r}·z, {r}·w are the components of a unit quaternion whose matrix is {r})"
                    ));
                }
            }
            if let Some(f) = &mut tr.float {
                if let FloatPoint::Sample(p) = &f.at {
                    f.at = FloatPoint::Sample(entries_of(&rotations, p));
                }
            }
        }
    }
}

/// `point` with the hidden components `R·x, R·y, R·z, R·w` of each rotation `R` replaced by
/// the entries `R_11 … R_33` of its matrix, where they were.
fn entries_of(rotations: &[String], point: &[(String, String)]) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = Vec::new();
    let mut done: Vec<&str> = Vec::new();
    for (n, v) in point {
        let Some(r) = n
            .split_once('·')
            .map(|(b, _)| b)
            .and_then(|b| rotations.iter().find(|r| r.as_str() == b))
        else {
            out.push((n.clone(), v.clone()));
            continue;
        };
        if done.contains(&r.as_str()) {
            continue;
        }
        done.push(r);
        let value = |c: &str| {
            point
                .iter()
                .find(|(m, _)| *m == format!("{r}·{c}"))
                .and_then(|(_, v)| BigRational::from_str(v.trim()).ok())
        };
        match (value("x"), value("y"), value("z"), value("w")) {
            (Some(x), Some(y), Some(z), Some(w)) => {
                for (i, row) in matrix(&x, &y, &z, &w).iter().enumerate() {
                    for (j, e) in row.iter().enumerate() {
                        out.push((format!("{r}_{}{}", i + 1, j + 1), e.to_string()));
                    }
                }
            }
            // A point whose quaternion is not rational (it never is on the sphere's rational
            // parametrisation) still names the matrix, not the quaternion.
            _ => out.push((
                r.clone(),
                "a rotation matrix with irrational entries".into(),
            )),
        }
    }
    out
}

/// A side condition on one hidden component of a rotation (`R·w ≠ 0`, possibly followed by
/// words) in the rotation's entries: `4 w² = 1 + R[1,1] + R[2,2] + R[3,3]` and its
/// counterparts for `x`, `y`, `z`; with the words after the formula, if any. A condition that
/// mentions a hidden component in any other way gives the words of a condition on `R`.
fn entries_condition(rotations: &[String], text: &str) -> Option<(String, Option<String>)> {
    let (formula, words) = match text.split_once(", ") {
        Some((f, w)) => (f, Some(w.to_string())),
        None => (text, None),
    };
    let r = rotations
        .iter()
        .find(|r| formula.contains(&format!("{r}·")))?;
    let single = formula
        .strip_suffix(" ≠ 0")
        .and_then(|f| f.strip_prefix(&format!("{r}·")));
    let (a, b, c) = match single {
        Some("w") => ("+", "+", "+"),
        Some("x") => ("+", "-", "-"),
        Some("y") => ("-", "+", "-"),
        Some("z") => ("-", "-", "+"),
        _ => return Some((format!("a condition on the entries of {r} holds"), words)),
    };
    Some((
        format!("1 {a} {r}[1, 1] {b} {r}[2, 2] {c} {r}[3, 3] ≠ 0"),
        words,
    ))
}

/// The rotation matrix of the quaternion `(x, y, z, w)` with `x² + y² + z² + w² = 1`.
fn matrix(
    x: &BigRational,
    y: &BigRational,
    z: &BigRational,
    w: &BigRational,
) -> [[BigRational; 3]; 3] {
    let one = BigRational::from_integer(1.into());
    let two = BigRational::from_integer(2.into());
    let t = |a: &BigRational, b: &BigRational| &two * a * b;
    [
        [
            &one - t(y, y) - t(z, z),
            t(x, y) - t(w, z),
            t(x, z) + t(w, y),
        ],
        [
            t(x, y) + t(w, z),
            &one - t(x, x) - t(z, z),
            t(y, z) - t(w, x),
        ],
        [
            t(x, z) - t(w, y),
            t(y, z) + t(w, x),
            &one - t(x, x) - t(y, y),
        ],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_condition_on_a_component_is_written_in_the_entries() {
        let r = ["R".to_string()];
        let (c, w) = entries_condition(&r, "R·w ≠ 0").expect("a condition on R");
        assert_eq!(c, "1 + R[1, 1] + R[2, 2] + R[3, 3] ≠ 0");
        assert_eq!(w, None);
        let (c, w) = entries_condition(&r, "R·y ≠ 0, in the branch where q_y² is largest")
            .expect("a condition on R");
        assert_eq!(c, "1 - R[1, 1] + R[2, 2] - R[3, 3] ≠ 0");
        assert_eq!(w.as_deref(), Some("in the branch where q_y² is largest"));
        assert!(entries_condition(&r, "q_w ≠ 0").is_none());
    }

    #[test]
    fn a_half_turn_is_shown_as_its_matrix() {
        let p = vec![
            ("a".to_string(), "1/2".to_string()),
            ("R·x".to_string(), "1".to_string()),
            ("R·y".to_string(), "0".to_string()),
            ("R·z".to_string(), "0".to_string()),
            ("R·w".to_string(), "0".to_string()),
        ];
        let out = entries_of(&["R".to_string()], &p);
        let names: Vec<&str> = out.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(
            names,
            ["a", "R_11", "R_12", "R_13", "R_21", "R_22", "R_23", "R_31", "R_32", "R_33"]
        );
        let vals: Vec<&str> = out.iter().skip(1).map(|(_, v)| v.as_str()).collect();
        assert_eq!(vals, ["1", "0", "0", "0", "-1", "0", "0", "0", "-1"]);
    }
}
