//! Regression tests from witnesses: `quatlab check --emit-tests pytest|rust`.
//!
//! For every step of a checked file that is refuted at an exact witness (a `refuted` step, and a
//! confirmed `erratum` or `mistake`), [`cases`] reads the witness out of the trace: each input
//! symbol's exact value with its correctly rounded `f64`, and both sides' exact values there
//! with theirs. [`pytest`] and [`rust`] write them out as a test file that calls the function
//! under test on the witness inputs and compares what it returns with the right side.
//!
//! The convention: the claim's **left side is the code under test** and its **right side what
//! it must equal**. A test written from a refuted step therefore fails against the code the
//! step transcribes (it returns the left side's value) and passes against a fix (it returns the
//! right side's). Values are lists in the language's own component order: a quaternion
//! `[x, y, z, w]` (vector part first, scalar part last), a vector `[x, y, z]`, a matrix a list
//! of rows; an angle is one number in radians.

mod pytest;
mod rust;

pub use pytest::pytest;
pub use rust::rust;

use crate::check::{FileTrace, Relation, StepTrace, Verdict};
use crate::lang::ast::Rel;
use num_rational::BigRational;

/// The language of the emitted tests.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// A pytest module, `test_<stem>_witnesses.py`.
    Pytest,
    /// A Rust integration test, `<stem>_witnesses.rs`.
    Rust,
}

impl Target {
    /// The name of the file emitted for the proof file at `path`: from its stem, with every
    /// character that cannot stand in a module name replaced by `_`.
    pub fn file_name(self, path: &str) -> String {
        let stem = std::path::Path::new(path)
            .file_stem()
            .map_or("proof".to_string(), |s| s.to_string_lossy().into_owned());
        let stem = ident(&stem);
        match self {
            Target::Pytest => format!("test_{stem}_witnesses.py"),
            Target::Rust => format!("{stem}_witnesses.rs"),
        }
    }
}

/// A number: its exact value as the report writes it, and the `f64` nearest to it.
#[derive(Clone, Debug, PartialEq)]
pub struct Num {
    /// The exact value (`-3/25`, `√2/2`).
    pub exact: String,
    /// The correctly rounded `f64` of the exact value.
    pub f64: f64,
}

/// A value at the witness: a number, or a list (a vector, a quaternion `[x, y, z, w]`, a row
/// of a matrix, a matrix as its rows).
#[derive(Clone, Debug, PartialEq)]
pub enum Val {
    /// A number.
    Num(Num),
    /// Components, in the language's order.
    List(Vec<Val>),
}

impl Val {
    /// The numbers, row by row.
    pub fn flat(&self) -> Vec<&Num> {
        match self {
            Val::Num(n) => vec![n],
            Val::List(v) => v.iter().flat_map(|x| x.flat()).collect(),
        }
    }
}

/// The kind of an input of the function under test.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InputKind {
    /// A real number.
    Scalar,
    /// An angle, in radians.
    Angle,
    /// A vector `[x, y, z]`.
    Vector,
    /// A quaternion `[x, y, z, w]`.
    Quaternion,
}

impl InputKind {
    /// The kind's name in the emitted comments.
    pub fn name(self) -> &'static str {
        match self {
            InputKind::Scalar => "scalar",
            InputKind::Angle => "angle in radians",
            InputKind::Vector => "vector [x, y, z]",
            InputKind::Quaternion => "quaternion [x, y, z, w]",
        }
    }
}

/// One argument of the function under test, at the witness.
#[derive(Clone, Debug, PartialEq)]
pub struct Input {
    /// The declared symbol.
    pub name: String,
    /// Its kind.
    pub kind: InputKind,
    /// Its value. An angle's number is its `f64` in radians, and its `exact` the exact
    /// cosine and sine that define it (an angle at a witness is not a rational number of
    /// radians).
    pub value: Val,
}

/// A regression test: one step refuted at a witness.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// The step's line.
    pub line: usize,
    /// The step as written, `LHS REL RHS`.
    pub source: String,
    /// The step's verdict (`refuted`, `erratum`).
    pub verdict: Verdict,
    /// Whether the sides are compared up to sign (`~`).
    pub up_to_sign: bool,
    /// The arguments of the function under test, in the order the witness assigns them.
    pub inputs: Vec<Input>,
    /// The left side at the witness: what the code the step transcribes returns.
    pub lhs: Val,
    /// The right side at the witness: what the code under test must return.
    pub rhs: Val,
    /// `lhs - rhs` there, as the report writes it.
    pub residual: String,
}

/// A step refuted at a witness that no test could be written for, and why.
#[derive(Clone, Debug, PartialEq)]
pub struct Skipped {
    /// The step's line.
    pub line: usize,
    /// Why.
    pub why: String,
}

/// The regression tests of a file: one [`Case`] per step refuted at a witness, and the steps
/// refuted at a witness that have none.
pub fn cases(f: &FileTrace) -> (Vec<Case>, Vec<Skipped>) {
    let mut out = Vec::new();
    let mut skipped = Vec::new();
    for st in f.steps() {
        if !matches!(st.verdict, Verdict::Refuted | Verdict::Erratum) {
            continue;
        }
        let (Relation::Rel(rel), Some(_)) = (st.relation, &st.witness) else {
            continue;
        };
        if !matches!(rel, Rel::Eq | Rel::Sim) {
            skipped.push(Skipped {
                line: st.line,
                why: format!(
                    "an `{}` step has no value the code must return",
                    rel.as_str()
                ),
            });
            continue;
        }
        match case(st, rel) {
            Ok(c) => out.push(c),
            Err(why) => skipped.push(Skipped {
                line: st.line,
                why: why.to_string(),
            }),
        }
    }
    (out, skipped)
}

/// Why no test can be written from a witness: a value or coordinate it cannot read.
#[derive(Clone, Debug, PartialEq, Eq)]
enum NoTest {
    /// The step has no witness.
    NoWitness,
    /// A side's value (`left` or `right`) is not a number or a list of numbers.
    Side(&'static str, String),
    /// A coordinate (`q_x`, `cos θ`) of the witness, with its value, is not a number.
    NotANumber(String, String),
    /// A witness coordinate that is no symbol (`cos(2θ)`, `x y`).
    NotAnInput(String),
    /// An angle shown in degrees, with its value, that is not an exact number of them.
    NotDegrees(String, String),
    /// A scalar symbol, with its value, that is not a number.
    NotAValue(String, String),
    /// The witness gives neither the sine nor a reading of the angle whose cosine is named.
    NoSine(String),
    /// An angle, with its reading in degrees, that cannot be read.
    Unreadable(String, String),
    /// A cosine, with its value, that is not a rational number.
    NotRational(String, String),
    /// The sine of this base is not rational at the witness.
    IrrationalSine(String),
}

impl std::fmt::Display for NoTest {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            NoTest::NoWitness => write!(f, "no witness"),
            NoTest::Side(which, text) => write!(
                f,
                "the {which} side's value `{text}` is not a number or a list of numbers"
            ),
            NoTest::NotANumber(key, v) => write!(f, "{key} = {v} is not a number"),
            NoTest::NotAnInput(key) => write!(f, "its witness coordinate `{key}` is not an input"),
            NoTest::NotDegrees(key, v) => {
                write!(f, "the angle {key} = {v} is not an exact number of degrees")
            }
            NoTest::NotAValue(key, v) => write!(f, "the value {key} = {v} is not a number"),
            NoTest::NoSine(cos_key) => write!(f, "the witness gives no sine for {cos_key}"),
            NoTest::Unreadable(name, reading) => {
                write!(f, "the angle {name} = {reading} cannot be read")
            }
            NoTest::NotRational(key, v) => write!(f, "{key} = {v} is not a rational number"),
            NoTest::IrrationalSine(base) => write!(f, "sin{base} is not rational at the witness"),
        }
    }
}

fn case(st: &StepTrace, rel: Rel) -> Result<Case, NoTest> {
    let w = st.witness.as_ref().ok_or(NoTest::NoWitness)?;
    let inputs = inputs(w)?;
    let side = |text: &str, which: &'static str| {
        parse_val(text).ok_or_else(|| NoTest::Side(which, text.to_string()))
    };
    let lhs = side(&w.lhs, "left")?;
    let rhs = side(&w.rhs, "right")?;
    Ok(Case {
        line: st.line,
        source: format!("{} {} {}", st.lhs, rel.as_str(), st.rhs),
        verdict: st.verdict,
        up_to_sign: rel == Rel::Sim,
        inputs,
        lhs,
        rhs,
        residual: w.residual.clone(),
    })
}

/// The inputs of a witness: its coordinates grouped into the symbols they belong to.
fn inputs(w: &crate::check::Witness) -> Result<Vec<Input>, NoTest> {
    let whole = &w.exact_point.shown;
    let lookup = |key: &str| {
        w.point
            .iter()
            .chain(whole.iter())
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.clone())
    };
    let mut out: Vec<Input> = Vec::new();
    for (key, value) in &w.point {
        // An unknown sign stands for a square root's sign; it is not an input.
        if key.starts_with('σ') {
            continue;
        }
        if let Some((base, _)) = component(key) {
            if out.iter().any(|i| i.name == base) {
                continue;
            }
            let quaternion = lookup(&format!("{base}_w")).is_some();
            let names: &[&str] = if quaternion {
                &["x", "y", "z", "w"]
            } else {
                &["x", "y", "z"]
            };
            let mut comps = Vec::new();
            for c in names {
                // A component the step does not depend on takes any value; the witness's own
                // point gives one.
                let v = lookup(&format!("{base}_{c}")).unwrap_or_else(|| "0".to_string());
                comps.push(Val::Num(number(&v).ok_or_else(|| {
                    NoTest::NotANumber(format!("the component {base}_{c}"), v.clone())
                })?));
            }
            out.push(Input {
                name: base.to_string(),
                kind: if quaternion {
                    InputKind::Quaternion
                } else {
                    InputKind::Vector
                },
                value: Val::List(comps),
            });
        } else if let Some((name, den)) = angle_base(key, "cos") {
            if out.iter().any(|i| i.name == name) {
                continue;
            }
            out.push(angle_input(w, name, den, value)?);
        } else if angle_base(key, "sin").is_some() {
            // Read with its cosine.
            continue;
        } else if key.contains(['(', ' ', '·']) {
            return Err(NoTest::NotAnInput(key.clone()));
        } else if let Some(deg) = value.strip_suffix('°') {
            // An angle shown in degrees.
            let d = parse_rational(deg)
                .ok_or_else(|| NoTest::NotDegrees(key.clone(), value.clone()))?;
            let rad = crate::num::rational_to_f64(&d) * std::f64::consts::PI / 180.0;
            out.push(Input {
                name: key.clone(),
                kind: InputKind::Angle,
                value: Val::Num(Num {
                    exact: value.clone(),
                    f64: rad,
                }),
            });
        } else {
            out.push(Input {
                name: key.clone(),
                kind: InputKind::Scalar,
                value: Val::Num(
                    number(value).ok_or_else(|| NoTest::NotAValue(key.clone(), value.clone()))?,
                ),
            });
        }
    }
    Ok(out)
}

/// `q_x` → `("q", "x")` for the components `x y z w`.
fn component(key: &str) -> Option<(&str, &str)> {
    let (base, c) = key.rsplit_once('_')?;
    (!base.is_empty() && matches!(c, "x" | "y" | "z" | "w") && !base.contains([' ', '(', '·']))
        .then_some((base, c))
}

/// `cos θ` → `(θ, 1)`, `cos(θ/2)` → `(θ, 2)`.
fn angle_base<'a>(key: &'a str, f: &str) -> Option<(&'a str, u32)> {
    let rest = key.strip_prefix(f)?;
    if let Some(name) = rest.strip_prefix(' ') {
        return (!name.contains(['(', ' ', '·'])).then_some((name, 1));
    }
    let inner = rest.strip_prefix('(')?.strip_suffix(')')?;
    let (name, d) = inner.split_once('/')?;
    let d: u32 = d.parse().ok()?;
    (!name.contains(['(', ' ', '·', '/']) && d > 0).then_some((name, d))
}

/// The angle `name` whose base `name/den` has the exact cosine `cos`: its sine from the
/// witness (shown, or the root of `1 - cos²` with the sign of the angle's reading), and the
/// angle in radians, `den · atan2(sin, cos)`.
fn angle_input(
    w: &crate::check::Witness,
    name: &str,
    den: u32,
    cos: &str,
) -> Result<Input, NoTest> {
    let base = if den == 1 {
        name.to_string()
    } else {
        format!("({name}/{den})")
    };
    let cos_key = if den == 1 {
        format!("cos {name}")
    } else {
        format!("cos{base}")
    };
    let sin_key = if den == 1 {
        format!("sin {name}")
    } else {
        format!("sin{base}")
    };
    let c = number(cos).ok_or_else(|| NoTest::NotANumber(cos_key.clone(), cos.to_string()))?;
    let shown_sin = w
        .point
        .iter()
        .chain(w.exact_point.shown.iter())
        .find(|(k, _)| *k == sin_key)
        .map(|(_, v)| v.clone());
    let s = match shown_sin {
        Some(v) => number(&v).ok_or_else(|| NoTest::NotANumber(sin_key.clone(), v.clone()))?,
        None => {
            // sin² = 1 - cos², with the sign of the angle's reading in degrees.
            let reading = w
                .angles
                .iter()
                .find(|(k, _)| k == name)
                .map(|(_, v)| v.clone())
                .ok_or_else(|| NoTest::NoSine(cos_key.clone()))?;
            let deg: f64 = reading
                .trim_end_matches('…')
                .trim_end_matches('°')
                .parse()
                .map_err(|_| NoTest::Unreadable(name.to_string(), reading.clone()))?;
            let negative = (deg / f64::from(den)).to_radians().sin() < 0.0;
            let c_exact = parse_rational(cos)
                .ok_or_else(|| NoTest::NotRational(cos_key.clone(), cos.to_string()))?;
            let one_minus = BigRational::from_integer(1.into()) - &c_exact * &c_exact;
            let root = rational_sqrt(&one_minus)
                .ok_or_else(|| NoTest::IrrationalSine(cos_key[3..].to_string()))?;
            let root = if negative { -root } else { root };
            Num {
                exact: show_rational(&root),
                f64: crate::num::rational_to_f64(&root),
            }
        }
    };
    let rad = f64::from(den) * s.f64.atan2(c.f64);
    Ok(Input {
        name: name.to_string(),
        kind: InputKind::Angle,
        value: Val::Num(Num {
            exact: format!("{cos_key} = {}, {sin_key} = {}", c.exact, s.exact),
            f64: rad,
        }),
    })
}

/// Parses a value as the report writes it: a number, `[a, b, c]` (a vector or a row),
/// `[[…], …]` (a matrix) or `(x, y, z, w)` (a quaternion).
fn parse_val(text: &str) -> Option<Val> {
    let t = text.trim();
    for (open, close) in [('[', ']'), ('(', ')')] {
        if t.starts_with(open) && matching_close(t) == Some(t.len() - close.len_utf8()) {
            let parts = split_top(&t[1..t.len() - 1]);
            // `(a + b)/2` is a number; `(x, y, z, w)` is a quaternion.
            if open == '[' || parts.len() > 1 {
                return parts
                    .iter()
                    .map(|p| parse_val(p))
                    .collect::<Option<Vec<_>>>()
                    .map(Val::List);
            }
        }
    }
    number(t).map(Val::Num)
}

/// The byte index of the bracket that closes the one `t` starts with.
fn matching_close(t: &str) -> Option<usize> {
    let mut depth = 0i32;
    for (i, ch) in t.char_indices() {
        match ch {
            '(' | '[' => depth += 1,
            ')' | ']' => {
                depth -= 1;
                if depth == 0 {
                    return Some(i);
                }
            }
            _ => {}
        }
    }
    None
}

/// `a, (b, c), [d]` split at its top-level commas.
fn split_top(t: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut depth = 0i32;
    let mut start = 0;
    for (i, ch) in t.char_indices() {
        match ch {
            '(' | '[' => depth += 1,
            ')' | ']' => depth -= 1,
            ',' if depth == 0 => {
                out.push(t[start..i].trim());
                start = i + 1;
            }
            _ => {}
        }
    }
    out.push(t[start..].trim());
    out
}

fn parse_rational(t: &str) -> Option<BigRational> {
    let t = t.trim().replace('−', "-");
    let (n, d) = match t.split_once('/') {
        Some((n, d)) => (n.trim().parse().ok()?, d.trim().parse().ok()?),
        None => (t.parse().ok()?, 1.into()),
    };
    let d: num_bigint::BigInt = d;
    (d != 0.into()).then(|| BigRational::new(n, d))
}

fn show_rational(q: &BigRational) -> String {
    if q.is_integer() {
        q.numer().to_string()
    } else {
        format!("{}/{}", q.numer(), q.denom())
    }
}

/// The rational square root of a non-negative rational, when it has one.
fn rational_sqrt(q: &BigRational) -> Option<BigRational> {
    use num_traits::Signed;
    if q.is_negative() {
        return None;
    }
    let (n, d) = (q.numer().sqrt(), q.denom().sqrt());
    (&n * &n == *q.numer() && &d * &d == *q.denom()).then(|| BigRational::new(n, d))
}

/// A number as the report writes it, with its correctly rounded `f64`: a rational directly,
/// anything else (`√2/2`, `(1 - √3)/2`) evaluated exactly in the language.
fn number(text: &str) -> Option<Num> {
    let exact = text.trim().to_string();
    if let Some(q) = parse_rational(&exact) {
        return Some(Num {
            f64: crate::num::rational_to_f64(&q),
            exact,
        });
    }
    let f = exact_f64(&exact)?;
    f.is_finite().then_some(Num { exact, f64: f })
}

/// The correctly rounded `f64` of a numeric expression, evaluated exactly.
fn exact_f64(text: &str) -> Option<f64> {
    use crate::lang::domain::ExactDomain;
    use crate::lang::eval::{Env, Evaluator, Value};
    use crate::scalar::Scalar;
    let (Some(e), diags) = crate::lang::parse_expr(text) else {
        return None;
    };
    if !diags.is_empty() {
        return None;
    }
    crate::exact::ex::with_fresh_ctx(|| {
        let ctx = crate::exact::ex::default_ctx();
        let env = Env::default();
        let mut dom = ExactDomain::new(ctx, Default::default());
        let v = Evaluator::new(&env, &mut dom).eval(&e).ok()?;
        match v {
            Value::Scalar(x) if x.is_numeric() && x.err().is_none() => Some(x.to_f64()),
            _ => None,
        }
    })
}

/// A name made of ASCII letters, digits and `_` (every other character `_`), not starting
/// with a digit.
pub(crate) fn ident(s: &str) -> String {
    let mut out: String = s
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    if out.is_empty() || out.starts_with(|c: char| c.is_ascii_digit()) {
        out.insert(0, '_');
    }
    out
}

/// An `f64` as a literal that reads back as the same `f64` (the shortest such decimal).
pub(crate) fn float_literal(x: f64) -> String {
    let s = format!("{x:?}");
    if s.contains(['.', 'e', 'E', 'N', 'i']) {
        s
    } else {
        format!("{s}.0")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_parse_in_the_languages_order() {
        let v = parse_val("(0, 0, (1 - √3)/2, √2/2)").unwrap();
        let nums = v.flat();
        assert_eq!(nums.len(), 4);
        assert_eq!(nums[2].exact, "(1 - √3)/2");
        // Correctly rounded: the f64 formula (1.0 - 3f64.sqrt()) / 2.0 is one unit off.
        assert_eq!(nums[2].f64, -0.36602540378443865);
        assert_ne!(nums[2].f64, (1.0 - 3f64.sqrt()) / 2.0);
        assert_eq!(nums[3].f64, std::f64::consts::FRAC_1_SQRT_2);
        let m = parse_val("[[1, -3/25], [0, 1/3]]").unwrap();
        assert_eq!(m.flat()[3].f64, 1.0 / 3.0);
        assert!(matches!(&m, Val::List(rows) if rows.len() == 2));
        assert_eq!(parse_val("-7/25").unwrap().flat()[0].f64, -0.28);
        assert!(parse_val("q_x + 1").is_none());
    }

    #[test]
    fn names_and_literals() {
        assert_eq!(
            Target::Pytest.file_name("a/b-c.proof"),
            "test_b_c_witnesses.py"
        );
        assert_eq!(Target::Rust.file_name("notes.md"), "notes_witnesses.rs");
        assert_eq!(float_literal(1.0), "1.0");
        assert_eq!(float_literal(-0.12), "-0.12");
        assert_eq!(angle_base("cos(θ/2)", "cos"), Some(("θ", 2)));
        assert_eq!(angle_base("cos θ", "cos"), Some(("θ", 1)));
        assert_eq!(angle_base("cos(t·θ)", "cos"), None);
        assert_eq!(component("q12_w"), Some(("q12", "w")));
    }
}
