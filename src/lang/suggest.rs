//! Did-you-mean: what a name that is not declared was probably meant to be.
//!
//! A name is compared with every declared symbol, its components and parts (`q_w`, `q_v`,
//! `u_x`, `M_11`), every `let` and every builtin function, by the optimal-string-alignment
//! edit distance (insertions, deletions, substitutions and swaps of two neighbours, each 1) on
//! the lowercased names; a name that differs only in case (`q_W`) is distance 0. The closest
//! candidate within reach wins (only a case difference for names of one or two characters, 1
//! edit for three or four, 2 for longer ones: `n` is not a slip for `q`); on a tie the one
//! declared first. A suggestion names what the candidate is: `did you mean
//! `q_w` (the scalar part of the quaternion `q`)?`.
//!
//! The ASCII letter `x` between two operands is usually the cross product: when `x` is not
//! declared, the message says to write `×` or `cross`.

use super::ast::{DeclKind, Func};
use std::collections::HashMap;

/// The optimal-string-alignment distance between two strings, counted in characters.
pub fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    // `prev2`, `prev` and `cur` are the rows for the prefixes of `a` of length i - 2, i - 1, i.
    let mut prev2: Vec<usize> = Vec::new();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, &ai) in a.iter().enumerate() {
        let mut cur = Vec::with_capacity(b.len() + 1);
        cur.push(i + 1);
        for (j, &bj) in b.iter().enumerate() {
            let left = cur.last().copied().unwrap_or(0);
            let up = prev.get(j + 1).copied().unwrap_or(0);
            let diag = prev.get(j).copied().unwrap_or(0);
            let mut d = (up + 1).min(left + 1).min(diag + usize::from(ai != bj));
            let swapped = i > 0 && j > 0 && a.get(i - 1) == Some(&bj) && b.get(j - 1) == Some(&ai);
            if swapped {
                if let Some(&t) = prev2.get(j - 1) {
                    d = d.min(t + 1);
                }
            }
            cur.push(d);
        }
        prev2 = std::mem::replace(&mut prev, cur);
    }
    prev.last().copied().unwrap_or(0)
}

/// How far a name of `len` characters may be from a suggestion.
fn reach(len: usize) -> usize {
    match len {
        0..=2 => 0,
        3..=4 => 1,
        _ => 2,
    }
}

/// The closest of `candidates` to `name` within reach, or `None`. A candidate equal to `name`
/// is skipped (it is not a suggestion); case differences cost nothing.
pub fn closest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let lower = name.to_lowercase();
    let limit = reach(name.chars().count());
    let mut best: Option<(usize, &'a str)> = None;
    for c in candidates {
        if c == name {
            continue;
        }
        let d = edit_distance(&lower, &c.to_lowercase());
        if d <= limit && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, c));
        }
    }
    best.map(|(_, c)| c)
}

/// A candidate name with what it is.
struct Candidate {
    name: String,
    what: String,
}

fn article(kind: DeclKind) -> &'static str {
    match kind {
        DeclKind::Angle => "an",
        _ => "a",
    }
}

/// Every name an expression may use, with what it is, in declaration order.
fn candidates(
    decls: &HashMap<String, DeclKind>,
    order: &[String],
    lets: &[&str],
) -> Vec<Candidate> {
    let mut out = Vec::new();
    for n in order {
        let Some(&kind) = decls.get(n) else {
            continue;
        };
        out.push(Candidate {
            name: n.clone(),
            what: format!("a declared {}", kind.keyword()),
        });
        let comps: &[&str] = match kind {
            DeclKind::Vector => &["x", "y", "z"],
            DeclKind::Quaternion => &["x", "y", "z", "w", "v"],
            _ => &[],
        };
        for c in comps {
            let what = match (kind, *c) {
                (DeclKind::Quaternion, "w") => format!("the scalar part of the quaternion `{n}`"),
                (DeclKind::Quaternion, "v") => format!("the vector part of the quaternion `{n}`"),
                (k, c) => format!("the `{c}` component of the {} `{n}`", k.keyword()),
            };
            out.push(Candidate {
                name: format!("{n}_{c}"),
                what,
            });
        }
    }
    for l in lets {
        out.push(Candidate {
            name: (*l).to_string(),
            what: "a `let`".into(),
        });
    }
    for f in Func::ALL {
        out.push(Candidate {
            name: f.name().to_string(),
            what: "the builtin function".into(),
        });
    }
    out
}

/// What to add to "undeclared name `NAME`": a did-you-mean (`; did you mean `q_w` (the
/// scalar part of the quaternion `q`)?`), the cross product for `x`, the components of a
/// declared base with an unknown subscript; or nothing.
pub fn undeclared_hint(
    name: &str,
    decls: &HashMap<String, DeclKind>,
    order: &[String],
    lets: &[&str],
) -> String {
    if name == "x" {
        return "; write the cross product as `×` or `cross` (the letter `x` is a name)".into();
    }
    let cands = candidates(decls, order, lets);
    let say = |best: &str| -> String {
        match cands.iter().find(|c| c.name == best) {
            Some(c) if c.what == "the builtin function" => {
                format!("; did you mean the builtin function `{best}`?")
            }
            Some(c) => format!("; did you mean `{best}` ({})?", c.what),
            None => String::new(),
        }
    };
    // A name that differs only in case.
    let lower = name.to_lowercase();
    if let Some(c) = cands
        .iter()
        .find(|c| c.name != name && c.name.to_lowercase() == lower)
    {
        return say(&c.name);
    }
    // A declared base with a subscript it does not have.
    if let Some((base, comp)) = name.rsplit_once('_') {
        let parts = match decls.get(base) {
            Some(DeclKind::Quaternion) => {
                Some("the components `_x`, `_y`, `_z`, `_w` and the vector part `_v`")
            }
            Some(DeclKind::Vector) => Some("the components `_x`, `_y` and `_z`"),
            Some(DeclKind::Matrix) => Some("the entries `M[r, c]`"),
            Some(DeclKind::Rotation) => Some("the entries `R[r, c]`"),
            Some(DeclKind::Scalar) | Some(DeclKind::Angle) => Some("no components"),
            None => None,
        };
        if let (Some(parts), Some(kind)) = (parts, decls.get(base)) {
            // One of its own parts, when exactly one is closest (`q_vv` for `q_v`; `u_w` is as
            // close to `u_x` as to `u_y`, so the parts are listed instead).
            let own: Vec<&str> = cands
                .iter()
                .map(|c| c.name.as_str())
                .filter(|c| c.rsplit_once('_').is_some_and(|(b, _)| b == base))
                .collect();
            let lower = name.to_lowercase();
            let dist = |c: &str| edit_distance(&lower, &c.to_lowercase());
            if let Some(best) = closest(name, own.iter().copied()) {
                if own.iter().filter(|c| dist(c) == dist(best)).count() == 1 {
                    return say(best);
                }
            }
            return format!(
                "; `{base}` is {} {} and has {parts}, not `_{comp}`",
                article(*kind),
                kind.keyword()
            );
        }
    }
    if let Some(best) = closest(name, cands.iter().map(|c| c.name.as_str())) {
        return say(best);
    }
    String::new()
}

/// For a name written as a call (`lerpp(u, v, t)`) that is not a builtin: the closest builtin
/// function, if one is within reach.
pub fn function(name: &str) -> Option<&'static str> {
    if Func::from_name(name).is_some() || name.chars().count() < 3 {
        return None;
    }
    closest(name, Func::ALL.iter().map(|f| f.name()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env(decls: &[(&str, DeclKind)]) -> (HashMap<String, DeclKind>, Vec<String>) {
        let map = decls.iter().map(|(n, k)| (n.to_string(), *k)).collect();
        let order = decls.iter().map(|(n, _)| n.to_string()).collect();
        (map, order)
    }

    #[test]
    fn distances() {
        assert_eq!(edit_distance("", ""), 0);
        assert_eq!(edit_distance("abc", ""), 3);
        assert_eq!(edit_distance("", "ab"), 2);
        assert_eq!(edit_distance("lerpp", "lerp"), 1);
        assert_eq!(edit_distance("axis_angel", "axis_angle"), 1);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("θ_1", "θ_2"), 1);
        assert_eq!(edit_distance("ab", "ba"), 1);
    }

    #[test]
    fn builtins_and_components() {
        let (d, o) = env(&[("q", DeclKind::Quaternion), ("u", DeclKind::Vector)]);
        assert_eq!(
            undeclared_hint("axis_angel", &d, &o, &[]),
            "; did you mean the builtin function `axis_angle`?"
        );
        assert_eq!(
            undeclared_hint("q_W", &d, &o, &[]),
            "; did you mean `q_w` (the scalar part of the quaternion `q`)?"
        );
        assert_eq!(
            undeclared_hint("u_w", &d, &o, &[]),
            "; `u` is a vector and has the components `_x`, `_y` and `_z`, not `_w`"
        );
        assert_eq!(undeclared_hint("n", &d, &o, &[]), "");
        assert_eq!(
            undeclared_hint("Q", &d, &o, &[]),
            "; did you mean `q` (a declared quaternion)?"
        );
        assert_eq!(
            undeclared_hint("q_vv", &d, &o, &[]),
            "; did you mean `q_v` (the vector part of the quaternion `q`)?"
        );
        assert!(undeclared_hint("x", &d, &o, &[]).contains("`×`"));
        assert_eq!(undeclared_hint("zzzzzz", &d, &o, &[]), "");
        assert_eq!(function("lerpp"), Some("lerp"));
        assert_eq!(function("slerp"), None);
        assert_eq!(function("qp"), None);
    }

    #[test]
    fn lets_and_unknown_subscripts() {
        let (d, o) = env(&[("p", DeclKind::Quaternion)]);
        assert_eq!(
            undeclared_hint("rotated", &d, &o, &["rotate"]),
            "; did you mean `rotate` (a `let`)?"
        );
        assert_eq!(
            undeclared_hint("p_abc", &d, &o, &[]),
            "; `p` is a quaternion and has the components `_x`, `_y`, `_z`, `_w` and the vector part `_v`, not `_abc`"
        );
    }
}
