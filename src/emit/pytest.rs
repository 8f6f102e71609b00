//! The pytest module of a file's regression tests.

use super::{float_literal, Case, Skipped, Val};

/// A Python string literal (a JSON string is one).
fn py_str(s: &str) -> String {
    serde_json::to_string(s).unwrap_or_else(|_| "\"\"".to_string())
}

/// A value as Python floats: a number, or nested lists.
fn py_val(v: &Val) -> String {
    match v {
        Val::Num(n) => float_literal(n.f64),
        Val::List(xs) => format!("[{}]", xs.iter().map(py_val).collect::<Vec<_>>().join(", ")),
    }
}

/// A value's exact components as Python strings, in the same nesting.
fn py_exact(v: &Val) -> String {
    match v {
        Val::Num(n) => py_str(&n.exact),
        Val::List(xs) => format!(
            "[{}]",
            xs.iter().map(py_exact).collect::<Vec<_>>().join(", ")
        ),
    }
}

const PRELUDE: &str = r#"
How to adopt it: name the function under test, `package.module:function`, in the environment
variable QUATLAB_UNDER_TEST (or write it into UNDER_TEST below); a step can name its own with
QUATLAB_UNDER_TEST_LINE_<line>. The function stands for the claim's left side: it is called
with the witness's inputs, positionally and in the order of INPUTS, and must return the value of
the claim's right side there, within TOLERANCE. Quaternions are lists [x, y, z, w] (vector part
first, scalar part last), vectors [x, y, z], matrices lists of rows, angles radians; the result
may be a number, a nested list or tuple, or anything with .tolist() (a numpy array).
Each input is the correctly rounded f64 of the exact witness, which EXACT keeps as text.
"""

import importlib
import math
import os

import pytest

UNDER_TEST = os.environ.get("QUATLAB_UNDER_TEST", "")
TOLERANCE = 1e-9


def _under_test(line):
    spec = os.environ.get("QUATLAB_UNDER_TEST_LINE_%d" % line, UNDER_TEST)
    if not spec:
        pytest.fail(
            "name the function under test: QUATLAB_UNDER_TEST=package.module:function "
            "(it computes the claim's left side; see this file's docstring)"
        )
    module, _, name = spec.partition(":")
    return getattr(importlib.import_module(module), name or "under_test")


def _flat(x):
    if hasattr(x, "tolist"):
        x = x.tolist()
    if isinstance(x, (list, tuple)):
        return [y for item in x for y in _flat(item)]
    return [float(x)]


def _close(got, expected):
    return len(got) == len(expected) and all(
        math.isclose(a, b, rel_tol=TOLERANCE, abs_tol=TOLERANCE) for a, b in zip(got, expected)
    )


def check(line, inputs, expected, up_to_sign=False):
    got = _flat(_under_test(line)(*[value for _, value in inputs]))
    want = _flat(expected)
    ok = _close(got, want) or (up_to_sign and _close(got, [-v for v in want]))
    assert ok, "line %d: the function returns %r at the witness; the right side is %r" % (
        line,
        got,
        want,
    )
"#;

/// The pytest module for the cases of the file at `path`.
pub fn pytest(path: &str, cases: &[Case], skipped: &[Skipped]) -> String {
    let mut s = String::new();
    s.push_str(&format!(
        "\"\"\"Regression tests from the exact witnesses of {}, written by `quatlab check --emit-tests pytest`.\n",
        path.replace('\\', "/").replace("\"\"\"", "'''")
    ));
    s.push_str(PRELUDE);
    for k in skipped {
        s.push_str(&format!(
            "\n# line {}: no test: {}\n",
            k.line,
            k.why.replace('\n', " ")
        ));
    }
    for c in cases {
        let name = format!("test_line_{}", c.line);
        s.push_str(&format!(
            "\n\n# line {} ({}): {}\n",
            c.line,
            c.verdict.as_str(),
            c.source.replace('\n', " ")
        ));
        s.push_str(&format!("LINE_{}_SOURCE = {}\n", c.line, py_str(&c.source)));
        s.push_str(&format!("LINE_{}_INPUTS = [\n", c.line));
        for i in &c.inputs {
            s.push_str(&format!(
                "    ({}, {}),  # {}\n",
                py_str(&i.name),
                py_val(&i.value),
                i.kind.name()
            ));
        }
        s.push_str("]\n");
        s.push_str(&format!("LINE_{}_EXACT = {{\n", c.line));
        for i in &c.inputs {
            s.push_str(&format!(
                "    {}: {},\n",
                py_str(&i.name),
                py_exact(&i.value)
            ));
        }
        s.push_str(&format!("    \"lhs\": {},\n", py_exact(&c.lhs)));
        s.push_str(&format!("    \"rhs\": {},\n", py_exact(&c.rhs)));
        s.push_str(&format!("    \"lhs - rhs\": {},\n", py_str(&c.residual)));
        s.push_str("}\n");
        s.push_str(&format!(
            "LINE_{}_LHS = {}  # the left side there: what the code as transcribed returns\n",
            c.line,
            py_val(&c.lhs)
        ));
        s.push_str(&format!(
            "LINE_{}_RHS = {}  # the right side there: what the code under test must return\n",
            c.line,
            py_val(&c.rhs)
        ));
        s.push_str(&format!(
            "\n\ndef {name}():\n    {}\n    check({}, LINE_{}_INPUTS, LINE_{}_RHS, up_to_sign={})\n",
            py_str(&format!("line {}: {}", c.line, c.source)),
            c.line,
            c.line,
            c.line,
            if c.up_to_sign { "True" } else { "False" }
        ));
    }
    s
}
