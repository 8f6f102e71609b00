//! Nothing a user types can crash the checker: arbitrary text, and arbitrary sequences of the
//! language's own tokens (which reach far deeper into the evaluator), are checked without a
//! panic, and every report renders.

use proptest::prelude::*;
use quatlab::check::check_source;
use quatlab::render::{json_report, text_file};

const TOKENS: &[&str] = &[
    "claim ",
    "=",
    "~",
    "≠",
    " ",
    "\n",
    "  = ",
    "q",
    "p",
    "u",
    "θ",
    "a",
    "(",
    ")",
    "[",
    "]",
    ",",
    "|",
    "‖",
    "*",
    "+",
    "-",
    "/",
    "^2",
    "²",
    "×",
    "·",
    "√",
    "sqrt(",
    "cos",
    "sin",
    "tan ",
    "45°",
    "180°",
    "π",
    "i",
    "j",
    "k",
    "q_w",
    "q_v",
    "p_x",
    "u_z",
    "R_x(",
    "R_z(",
    "matrix(",
    "quat_from_matrix(",
    "quat_from_matrix_robust(",
    "axis_angle(",
    "slerp(",
    "lerp(",
    "trace(",
    "det(",
    "inverse(",
    "transpose(",
    "homogeneous(",
    "0",
    "1",
    "2",
    "1/2",
    "0.5",
    "θ/2",
    "with q_w = ",
    "assume |q| = 1\n",
    "assume q_w ≠ 0\n",
    "assume p_w = 0\n",
    "quaternion p, q\n",
    "vector u\n",
    "angle θ\n",
    "scalar a\n",
    "let M = ",
    "show ",
    "section: s\n",
    " by \"x\"",
    " erratum \"y\"",
    "^T",
    "[1, 2]",
    "[[1, 0], [0, 1]]",
    "M[2, 1]",
];

fn tokens() -> impl Strategy<Value = String> {
    prop::collection::vec(prop::sample::select(TOKENS), 0..40).prop_map(|v| v.concat())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, .. ProptestConfig::default() })]

    #[test]
    fn arbitrary_text_never_panics(src in ".{0,200}") {
        let t = check_source("fuzz.proof", &src);
        let _ = text_file(&t);
        let _ = json_report(std::slice::from_ref(&t));
    }

    #[test]
    fn arbitrary_token_sequences_never_panic(body in tokens()) {
        let src = format!("quaternion p, q\nvector u\nangle θ\nscalar a\n{body}\n");
        let t = check_source("fuzz.proof", &src);
        let _ = text_file(&t);
        let _ = json_report(std::slice::from_ref(&t));
    }
}
