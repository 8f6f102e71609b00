//! The Rust integration test of a file's regression tests.

use super::{float_literal, Case, InputKind, Skipped, Val};

/// A value as Rust `f64` literals: a number, or nested arrays.
fn rs_val(v: &Val) -> String {
    match v {
        Val::Num(n) => float_literal(n.f64),
        Val::List(xs) => format!("[{}]", xs.iter().map(rs_val).collect::<Vec<_>>().join(", ")),
    }
}

/// A value's exact components, for a comment.
fn exact(v: &Val) -> String {
    match v {
        Val::Num(n) => n.exact.clone(),
        Val::List(xs) => format!("[{}]", xs.iter().map(exact).collect::<Vec<_>>().join(", ")),
    }
}

fn comment(s: &str) -> String {
    s.replace(['\n', '\r'], " ")
}

const PRELUDE: &str = r#"//!
//! How to adopt it: put this file into the crate's `tests/` and name the function under test in
//! the one `use` line below (`use my_crate::rotation::quat_to_matrix as under_test;`). The
//! function stands for the claim's left side: it is called with the witness's inputs in the
//! order of the step's comment, and must return the value of the claim's right side there,
//! within `TOLERANCE`. Quaternions are `[f64; 4]` in the order [x, y, z, w] (vector part first,
//! scalar part last), vectors `[f64; 3]`, angles `f64` radians; the result may be an `f64`, an
//! array, an array of rows, or a `Vec` of either. Each input is the correctly rounded `f64` of
//! the exact witness, which the comments keep.

use UNSET_NAME_THE_FUNCTION_UNDER_TEST as under_test; // e.g. `use my_crate::rotation::quat_to_matrix as under_test;`

const TOLERANCE: f64 = 1e-9;

/// A result of the function under test, as its numbers row by row.
trait Flat {
    fn flat(&self) -> Vec<f64>;
}

impl Flat for f64 {
    fn flat(&self) -> Vec<f64> {
        vec![*self]
    }
}

impl<T: Flat, const N: usize> Flat for [T; N] {
    fn flat(&self) -> Vec<f64> {
        self.iter().flat_map(Flat::flat).collect()
    }
}

impl<T: Flat> Flat for Vec<T> {
    fn flat(&self) -> Vec<f64> {
        self.iter().flat_map(Flat::flat).collect()
    }
}

fn close(got: &[f64], want: &[f64]) -> bool {
    got.len() == want.len()
        && got
            .iter()
            .zip(want)
            .all(|(a, b)| (a - b).abs() <= TOLERANCE * 1f64.max(a.abs()).max(b.abs()))
}

fn check(line: usize, got: &dyn Flat, want: &dyn Flat, up_to_sign: bool) {
    let (got, want) = (got.flat(), want.flat());
    let negated: Vec<f64> = want.iter().map(|v| -v).collect();
    assert!(
        close(&got, &want) || (up_to_sign && close(&got, &negated)),
        "line {line}: the function returns {got:?} at the witness; the right side is {want:?}"
    );
}
"#;

/// The Rust test file for the cases of the file at `path`.
pub fn rust(path: &str, cases: &[Case], skipped: &[Skipped]) -> String {
    let mut s = format!(
        "//! Regression tests from the exact witnesses of {}, written by `quatlab check --emit-tests rust`.\n",
        comment(path)
    );
    s.push_str(PRELUDE);
    for k in skipped {
        s.push_str(&format!(
            "\n// line {}: no test: {}\n",
            k.line,
            comment(&k.why)
        ));
    }
    for c in cases {
        s.push_str(&format!(
            "\n/// line {} ({}): `{}`\n///\n/// The witness, exactly:\n",
            c.line,
            c.verdict.as_str(),
            comment(&c.source)
        ));
        for i in &c.inputs {
            s.push_str(&format!(
                "/// - {} ({}) = {}\n",
                comment(&i.name),
                i.kind.name(),
                comment(&exact(&i.value))
            ));
        }
        s.push_str(&format!(
            "///\n/// There the left side is {} (what the code as transcribed returns), the right side {}\n/// (what the code under test must return), and lhs - rhs = {}.\n",
            comment(&exact(&c.lhs)),
            comment(&exact(&c.rhs)),
            comment(&c.residual)
        ));
        s.push_str(&format!("#[test]\nfn line_{}() {{\n", c.line));
        let mut args = Vec::new();
        for (k, i) in c.inputs.iter().enumerate() {
            let ty = match i.kind {
                InputKind::Scalar | InputKind::Angle => "f64".to_string(),
                InputKind::Vector => "[f64; 3]".to_string(),
                InputKind::Quaternion => "[f64; 4]".to_string(),
            };
            let var = format!("a{k}");
            s.push_str(&format!(
                "    let {var}: {ty} = {}; // {}\n",
                rs_val(&i.value),
                comment(&i.name)
            ));
            args.push(var);
        }
        s.push_str(&format!("    let rhs = {};\n", rs_val(&c.rhs)));
        s.push_str(&format!(
            "    check({}, &under_test({}), &rhs, {});\n}}\n",
            c.line,
            args.join(", "),
            c.up_to_sign
        ));
    }
    s
}
