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

/// A small deterministic generator for typed expressions.
struct Gen(u64);

impl Gen {
    fn next(&mut self, n: usize) -> usize {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 33) as usize) % n.max(1)
    }

    fn pick<'a>(&mut self, xs: &[&'a str]) -> &'a str {
        xs[self.next(xs.len())]
    }

    /// An expression of a kind: 's' scalar, 'v' vector, 'q' quaternion, 'm' 3×3 matrix.
    fn expr(&mut self, kind: char, depth: u32) -> String {
        if depth == 0 || self.next(3) == 0 {
            return match kind {
                's' => self
                    .pick(&[
                        "a",
                        "q_w",
                        "u_x",
                        "1",
                        "2",
                        "1/2",
                        "√2",
                        "cos θ",
                        "sin(θ/2)",
                        "cos(45°)",
                        "0",
                    ])
                    .into(),
                'v' => self
                    .pick(&["u", "p_v", "q_v", "[1, 0, 0]", "[a, 1, 2]"])
                    .into(),
                'q' => self
                    .pick(&[
                        "p",
                        "q",
                        "i",
                        "j",
                        "k",
                        "axis_angle(u, θ)",
                        "(1, 2, 2, 0)/3",
                    ])
                    .into(),
                _ => self
                    .pick(&[
                        "R_x(θ)",
                        "R_z(45°)",
                        "R_y(180°)",
                        "matrix(q)",
                        "[[1, 0, 0], [0, 0, -1], [0, 1, 0]]",
                    ])
                    .into(),
            };
        }
        let d = depth - 1;
        match (kind, self.next(6)) {
            ('s', 0) => format!("({} + {})", self.expr('s', d), self.expr('s', d)),
            ('s', 1) => format!("{} {}", self.expr('s', d), self.expr('s', d)),
            ('s', 2) => format!("({} · {})", self.expr('v', d), self.expr('v', d)),
            ('s', 3) => format!("|{}|²", self.expr('q', d)),
            ('s', 4) => format!("trace({})", self.expr('m', d)),
            ('s', _) => format!("sqrt({}²)", self.expr('s', d)),
            ('v', 0) => format!("({} + {})", self.expr('v', d), self.expr('v', d)),
            ('v', 1) => format!("{} {}", self.expr('s', d), self.expr('v', d)),
            ('v', 2) => format!("({} × {})", self.expr('v', d), self.expr('v', d)),
            ('v', 3) => format!("vector({})", self.expr('q', d)),
            ('v', 4) => format!("{} {}", self.expr('m', d), self.expr('v', d)),
            ('v', _) => format!("-{}", self.expr('v', d)),
            ('q', 0) => format!("{} {}", self.expr('q', d), self.expr('q', d)),
            ('q', 1) => format!("({})*", self.expr('q', d)),
            ('q', 2) => format!("({}, {})", self.expr('v', d), self.expr('s', d)),
            ('q', 3) => format!("({} - {})", self.expr('q', d), self.expr('q', d)),
            ('q', 4) => format!("quat_from_matrix_robust({})", self.expr('m', d)),
            ('q', _) => format!("{} {}", self.expr('s', d), self.expr('q', d)),
            (_, 0) => format!("{} {}", self.expr('m', d), self.expr('m', d)),
            (_, 1) => format!("transpose({})", self.expr('m', d)),
            (_, 2) => format!("matrix({})", self.expr('q', d)),
            (_, 3) => format!("({} + {})", self.expr('m', d), self.expr('m', d)),
            (_, 4) => format!("{} {}", self.expr('s', d), self.expr('m', d)),
            (_, _) => format!("R_z({})", self.pick(&["θ", "θ/2", "90°", "-45°", "θ + π"])),
        }
    }

    fn file(&mut self) -> String {
        let mut s = String::from("quaternion p, q\nvector u\nangle θ\nscalar a\n");
        s.push_str(self.pick(&[
            "",
            "assume |q| = 1\n",
            "assume |u| = 1\n",
            "assume p_w = 0\n",
            "assume q_w ≠ 0\n",
            "assume |u| = 1\nassume q = axis_angle(u, θ)\n",
        ]));
        for _ in 0..1 + self.next(3) {
            let kind = ['s', 'v', 'q', 'm'][self.next(4)];
            let rel = self.pick(&["=", "=", "~", "≠"]);
            s.push_str(&format!(
                "claim {} {rel} {}\n",
                self.expr(kind, 3),
                self.expr(kind, 3)
            ));
        }
        let kind = ['s', 'v', 'q', 'm'][self.next(4)];
        s.push_str(&format!("show {}\n", self.expr(kind, 2)));
        s
    }
}

fn file() -> impl Strategy<Value = String> {
    any::<u64>().prop_map(|seed| Gen(seed).file())
}

proptest! {
    // QUATLAB_FUZZ_CASES=20000 cargo test --release --test robustness runs a longer campaign.
    #![proptest_config(ProptestConfig {
        cases: std::env::var("QUATLAB_FUZZ_CASES").ok().and_then(|c| c.parse().ok()).unwrap_or(300),
        .. ProptestConfig::default()
    })]

    #[test]
    fn arbitrary_text_never_panics(src in ".{0,200}") {
        let t = check_source("fuzz.proof", &src);
        let _ = text_file(&t);
        let _ = json_report(std::slice::from_ref(&t));
    }

    #[test]
    fn arbitrary_expressions_never_panic(src in file()) {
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

/// The grammar-based fuzzer must reach the decision procedure, not only the parser and the
/// type checker: with a fixed seed, a good share of the generated files have a decided step.
#[test]
fn generated_files_reach_the_decision_procedure() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
    let mut runner = TestRunner::new_with_rng(
        Config::default(),
        TestRng::from_seed(RngAlgorithm::ChaCha, &[7; 32]),
    );
    let strategy = file();
    let (mut decided, total) = (0, 200);
    for _ in 0..total {
        let Ok(tree) = strategy.new_tree(&mut runner) else {
            continue;
        };
        let t = check_source("fuzz.proof", &tree.current());
        if t.steps()
            .any(|s| s.verdict != quatlab::check::Verdict::Error)
        {
            decided += 1;
        }
    }
    eprintln!("{decided} of {total} generated files had a decided step");
    assert!(
        decided * 2 >= total,
        "only {decided} of {total} generated files had a decided step"
    );
}
