//! Practice sheets with exact answer keys.
//!
//! Each question is built from numbers that are pleasant by hand: small integers, and rational
//! unit quaternions from Pythagorean quadruples such as `(1, 2, 2, 0)/3`. Every answer is
//! computed by the exact engine (a generated proof file with `show`) and then checked by a
//! second generated proof (`claim QUESTION = ANSWER` and a few identities around it), which must
//! verify step by step; a question whose check fails is never put on a sheet. The generator is
//! a seeded splitmix64 (`exact::point::Rng`), so the same seed gives the same sheet on every machine.
//!
//! ```
//! use quatlab::exercises::{generate, SheetOptions, Topic};
//!
//! let opts = SheetOptions { topics: vec![Topic::FromMatrix], count: 2, seed: 7 };
//! let sheet = generate(&opts).unwrap();
//! assert_eq!(sheet.questions.len(), 2);
//! assert_eq!(sheet, generate(&opts).unwrap());
//! ```

use crate::check::{check_source, Item, Verdict};
use crate::exact::point::Rng;
use std::fmt;

/// A piece of running text: words, an inline formula, or a displayed formula. Formulas are
/// proof-language source (a relation `a = b` is allowed).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Piece {
    /// Plain words.
    Text(String),
    /// An inline formula.
    Math(String),
    /// A displayed formula.
    Display(String),
}

fn text(s: &str) -> Piece {
    Piece::Text(s.to_string())
}

fn math(s: impl Into<String>) -> Piece {
    Piece::Math(s.into())
}

/// One part of a question and its answer.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Part {
    /// What is asked.
    pub ask: Vec<Piece>,
    /// The answer, as it appears in the key.
    pub answer: Vec<Piece>,
}

/// A question.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Question {
    /// Its topic.
    pub topic: Topic,
    /// The setting (the given values).
    pub intro: Vec<Piece>,
    /// The parts, each with its answer.
    pub parts: Vec<Part>,
    /// The claims that the exact checker verified for this question.
    pub checked: Vec<String>,
}

/// A practice sheet.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Sheet {
    /// The title.
    pub title: String,
    /// The seed it was generated from.
    pub seed: u64,
    /// The conventions and instructions at the top.
    pub preamble: Vec<Piece>,
    /// The questions.
    pub questions: Vec<Question>,
}

/// The topics of the questions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Topic {
    /// Hamilton products `p q` and `q p`.
    Hamilton,
    /// Conjugates, norms and inverses.
    ConjugateNorm,
    /// Rotating a vector with `q p q*`.
    Rotate,
    /// Quaternion → matrix.
    ToMatrix,
    /// Matrix → quaternion, half turns included.
    FromMatrix,
    /// Composing two rotations.
    Compose,
    /// Products of Euler rotations `R_x(α) R_y(β) R_z(γ)`.
    Euler,
}

impl Topic {
    /// Every topic, in the order of the lecture.
    pub const ALL: [Topic; 7] = [
        Topic::Hamilton,
        Topic::ConjugateNorm,
        Topic::Rotate,
        Topic::ToMatrix,
        Topic::FromMatrix,
        Topic::Compose,
        Topic::Euler,
    ];

    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Topic::Hamilton => "hamilton",
            Topic::ConjugateNorm => "conjugate-norm",
            Topic::Rotate => "rotate",
            Topic::ToMatrix => "to-matrix",
            Topic::FromMatrix => "from-matrix",
            Topic::Compose => "compose",
            Topic::Euler => "euler",
        }
    }

    /// A heading for the topic.
    pub fn title(self) -> &'static str {
        match self {
            Topic::Hamilton => "Hamilton products",
            Topic::ConjugateNorm => "Conjugates and norms",
            Topic::Rotate => "Rotating a vector with q p q*",
            Topic::ToMatrix => "Quaternion to matrix",
            Topic::FromMatrix => "Matrix to quaternion",
            Topic::Compose => "Composing rotations",
            Topic::Euler => "Euler products",
        }
    }

    /// The topics named by a command-line value: a topic name, or `all`.
    pub fn parse_list(names: &[String]) -> Result<Vec<Topic>, ExerciseError> {
        let mut out = Vec::new();
        for n in names
            .iter()
            .flat_map(|n| n.split(','))
            .map(str::trim)
            .filter(|n| !n.is_empty())
        {
            if n == "all" {
                out.extend(Topic::ALL);
                continue;
            }
            match Topic::ALL.into_iter().find(|t| t.name() == n) {
                Some(t) => out.push(t),
                None => return Err(ExerciseError::UnknownTopic(n.to_string())),
            }
        }
        if out.is_empty() {
            out.extend(Topic::ALL);
        }
        let mut seen = Vec::new();
        out.retain(|t| {
            let new = !seen.contains(t);
            seen.push(*t);
            new
        });
        Ok(out)
    }
}

/// What goes on a sheet.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SheetOptions {
    /// The topics, taken in turn.
    pub topics: Vec<Topic>,
    /// The number of questions.
    pub count: usize,
    /// The seed.
    pub seed: u64,
}

/// The most questions on one sheet.
pub const MAX_COUNT: usize = 200;

/// Why a sheet could not be made.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ExerciseError {
    /// A topic name that does not exist.
    UnknownTopic(String),
    /// A count of zero or above [`MAX_COUNT`].
    BadCount(usize),
    /// The exact check of a generated answer failed every time (a bug, reported rather than
    /// printed on a sheet): the last failure.
    CheckFailed(CheckFailure),
}

/// Why a drawn question was not put on a sheet.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum CheckFailure {
    /// The draw makes a poor question (the zero vector, two zero angles); it is drawn again.
    Unpleasant(&'static str),
    /// The generated proof text has a syntax error (rendered with its line).
    Syntax(String),
    /// An answer could not be computed: the `show` of `expr` on `line` is an error.
    NoValue {
        /// The line of the generated proof.
        line: usize,
        /// The expression shown.
        expr: String,
        /// The checker's message.
        message: String,
    },
    /// An answer is not a plain exact value: it depends on an unknown sign `±`.
    NotPlain(String),
    /// The checker gave another number of values or steps than the generated proof asks for.
    Missing {
        /// How many were asked for.
        expected: usize,
        /// The generated proof.
        source: String,
    },
    /// A generated claim is not verified.
    NotVerified {
        /// The line of the generated proof.
        line: usize,
        /// The step, `LHS REL RHS`.
        step: String,
        /// Its verdict.
        verdict: Verdict,
        /// The checker's message.
        message: String,
    },
}

impl fmt::Display for CheckFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CheckFailure::Unpleasant(why) => f.write_str(why),
            CheckFailure::Syntax(rendered) => f.write_str(rendered),
            CheckFailure::NoValue {
                line,
                expr,
                message,
            } => write!(f, "line {line}: show {expr}: {message}"),
            CheckFailure::NotPlain(v) => write!(f, "the value {v} is not a plain exact value"),
            CheckFailure::Missing { expected, source } => {
                write!(f, "expected {expected} results from\n{source}")
            }
            CheckFailure::NotVerified {
                line,
                step,
                verdict,
                message,
            } => write!(f, "line {line}: {step} ({}): {message}", verdict.as_str()),
        }
    }
}

impl fmt::Display for ExerciseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ExerciseError::UnknownTopic(t) => {
                let names: Vec<&str> = Topic::ALL.iter().map(|t| t.name()).collect();
                write!(
                    f,
                    "unknown topic `{t}`; the topics are {} and all",
                    names.join(", ")
                )
            }
            ExerciseError::BadCount(n) => {
                write!(f, "the count must be between 1 and {MAX_COUNT}, not {n}")
            }
            ExerciseError::CheckFailed(why) => {
                write!(f, "a generated answer did not check exactly: {why}")
            }
        }
    }
}

impl std::error::Error for ExerciseError {}

/// How many times a question is drawn again when its check fails.
const TRIES: usize = 20;

/// Generates a sheet.
pub fn generate(opts: &SheetOptions) -> Result<Sheet, ExerciseError> {
    if opts.count == 0 || opts.count > MAX_COUNT {
        return Err(ExerciseError::BadCount(opts.count));
    }
    let topics = if opts.topics.is_empty() {
        Topic::ALL.to_vec()
    } else {
        opts.topics.clone()
    };
    let mut rng = Rng::new(opts.seed);
    let mut questions = Vec::new();
    let mut from_matrix_count = 0usize;
    for n in 0..opts.count {
        let topic = topics[n % topics.len()];
        let mut last = CheckFailure::Unpleasant("no attempt");
        let mut done = None;
        for _ in 0..TRIES {
            let attempt = match topic {
                Topic::Hamilton => hamilton(&mut rng),
                Topic::ConjugateNorm => conjugate_norm(&mut rng),
                Topic::Rotate => rotate(&mut rng),
                Topic::ToMatrix => to_matrix(&mut rng),
                Topic::FromMatrix => from_matrix(&mut rng, from_matrix_count.is_multiple_of(2)),
                Topic::Compose => compose(&mut rng),
                Topic::Euler => euler(&mut rng),
            };
            match attempt {
                Ok(q) => {
                    done = Some(q);
                    break;
                }
                Err(e) => last = e,
            }
        }
        match done {
            Some(q) => questions.push(q),
            None => return Err(ExerciseError::CheckFailed(last)),
        }
        if topic == Topic::FromMatrix {
            from_matrix_count += 1;
        }
    }
    let title = match topics.as_slice() {
        [t] => format!("Practice sheet: {}", t.title().to_lowercase()),
        _ => "Practice sheet: quaternions and rotations".to_string(),
    };
    let preamble = vec![
        text("Quaternions are written "),
        math("(x, y, z, w) = x i + y j + z k + w"),
        text(", vector part first, as in the lecture; a vector "),
        math("p"),
        text(" is the pure quaternion "),
        math("(p, 0)"),
        text(". Rotation matrices act on column vectors. Work exactly, with fractions and square roots. The answer key is on a separate page; every answer in it was computed and checked exactly by quatlab. "),
        text(&format!("Seed {}: the same seed gives the same sheet.", opts.seed)),
    ];
    Ok(Sheet {
        title,
        seed: opts.seed,
        preamble,
        questions,
    })
}

// ---------------------------------------------------------------------------------------------
// The exact engine, through generated proof files.

/// The exact values of `exprs` after the declarations `pre`.
fn values(pre: &str, exprs: &[&str]) -> Result<Vec<String>, CheckFailure> {
    let mut src = pre.to_string();
    for e in exprs {
        src.push_str(&format!("show {e}\n"));
    }
    let f = check_source("<exercise>", &src);
    if let Some(e) = f.syntax_errors.first() {
        return Err(CheckFailure::Syntax(e.rendered.to_string()));
    }
    let mut shows = Vec::new();
    for i in &f.items {
        match i {
            Item::Show(s) => shows.push(s.exact.clone()),
            // A `show` that cannot be evaluated is an error step in the trace.
            Item::Step(s) if s.verdict == Verdict::Error => {
                return Err(CheckFailure::NoValue {
                    line: s.line,
                    expr: s.lhs.to_string(),
                    message: s.message.to_string(),
                })
            }
            _ => {}
        }
    }
    if shows.len() != exprs.len() {
        return Err(CheckFailure::Missing {
            expected: exprs.len(),
            source: src,
        });
    }
    // A value with an unknown sign `σ` is displayed with `±`.
    if let Some(bad) = shows.iter().find(|s| s.contains('±')) {
        return Err(CheckFailure::NotPlain(bad.clone()));
    }
    Ok(shows)
}

/// Checks that every claim holds exactly after the declarations `pre`; returns the claims.
fn verify(pre: &str, claims: &[String]) -> Result<Vec<String>, CheckFailure> {
    let mut src = pre.to_string();
    for c in claims {
        src.push_str(&format!("claim {c}\n"));
    }
    let f = check_source("<exercise check>", &src);
    if let Some(e) = f.syntax_errors.first() {
        return Err(CheckFailure::Syntax(e.rendered.to_string()));
    }
    let steps: Vec<_> = f.steps().collect();
    if steps.len() != claims.len() {
        return Err(CheckFailure::Missing {
            expected: claims.len(),
            source: src,
        });
    }
    if let Some(s) = steps.iter().find(|s| s.verdict != Verdict::Verified) {
        return Err(CheckFailure::NotVerified {
            line: s.line,
            step: format!("{} {} {}", s.lhs, s.relation, s.rhs),
            verdict: s.verdict,
            message: s.message.to_string(),
        });
    }
    Ok(claims.to_vec())
}

// ---------------------------------------------------------------------------------------------
// Pleasant numbers.

/// The Pythagorean quadruples `a² + b² + c² + d² = n²` with `n ≤ 7`, `0 ≤ a ≤ b ≤ c ≤ d`, at
/// least two nonzero entries and no common factor.
fn quadruples() -> Vec<([i64; 4], i64)> {
    let mut out = Vec::new();
    for n in 2..=7i64 {
        for a in 0..=n {
            for b in a..=n {
                for c in b..=n {
                    for d in c..=n {
                        let nonzero = [a, b, c, d].iter().filter(|x| **x != 0).count();
                        if a * a + b * b + c * c + d * d == n * n
                            && nonzero >= 2
                            && gcd(gcd(gcd(a, b), gcd(c, d)), n) == 1
                        {
                            out.push(([a, b, c, d], n));
                        }
                    }
                }
            }
        }
    }
    out
}

fn gcd(a: i64, b: i64) -> i64 {
    if b == 0 {
        a.abs()
    } else {
        gcd(b, a % b)
    }
}

/// A random rational unit quaternion `(x, y, z, w)/n`: a half turn (`w = 0`) when `half_turn`,
/// else one with `w ≠ 0`.
fn unit_quat(rng: &mut Rng, half_turn: bool) -> ([i64; 4], i64) {
    let all = quadruples();
    let pool: Vec<&([i64; 4], i64)> = all
        .iter()
        .filter(|(q, _)| !half_turn || q.contains(&0))
        .collect();
    let (base, n) = pool[rng.range(0, pool.len() as i64 - 1) as usize];
    let mut c = *base;
    for i in (1..4).rev() {
        let j = rng.range(0, i as i64) as usize;
        c.swap(i, j);
    }
    for x in c.iter_mut() {
        if rng.range(0, 1) == 1 {
            *x = -*x;
        }
    }
    // Put a zero in w for a half turn, and a nonzero entry there otherwise.
    if half_turn {
        if let Some(z) = c.iter().position(|x| *x == 0) {
            c.swap(z, 3);
        }
    } else if c[3] == 0 {
        if let Some(nz) = c.iter().position(|x| *x != 0) {
            c.swap(nz, 3);
        }
    }
    (c, *n)
}

/// A quaternion with small integer components, at least two of them nonzero.
fn small_quat(rng: &mut Rng) -> [i64; 4] {
    loop {
        let c = [
            rng.range(-3, 3),
            rng.range(-3, 3),
            rng.range(-3, 3),
            rng.range(-3, 3),
        ];
        if c.iter().filter(|x| **x != 0).count() >= 2 {
            return c;
        }
    }
}

fn quat_src(c: [i64; 4], n: i64) -> String {
    let body = format!("({}, {}, {}, {})", c[0], c[1], c[2], c[3]);
    if n == 1 {
        body
    } else {
        format!("{body}/{n}")
    }
}

fn lets(defs: &[(&str, &str)]) -> String {
    defs.iter()
        .map(|(n, v)| format!("let {n} = {v}\n"))
        .collect()
}

fn eq(a: &str, b: &str) -> String {
    format!("{a} = {b}")
}

// ---------------------------------------------------------------------------------------------
// The topics.

fn hamilton(rng: &mut Rng) -> Result<Question, CheckFailure> {
    let (p, q) = (quat_src(small_quat(rng), 1), quat_src(small_quat(rng), 1));
    let pre = lets(&[("p", &p), ("q", &q)]);
    let v = values(&pre, &["p q", "q p"])?;
    let checked = verify(
        &pre,
        &[
            eq("p q", &v[0]),
            eq("q p", &v[1]),
            "(p q)* = q* p*".to_string(),
        ],
    )?;
    Ok(Question {
        topic: Topic::Hamilton,
        intro: vec![
            text("Let "),
            math(eq("p", &p)),
            text(" and "),
            math(eq("q", &q)),
            text(". Compute the Hamilton products:"),
        ],
        parts: vec![
            part(vec![math("p q")], &eq("p q", &v[0])),
            part(vec![math("q p")], &eq("q p", &v[1])),
        ],
        checked,
    })
}

fn part(ask: Vec<Piece>, answer: &str) -> Part {
    Part {
        ask,
        answer: vec![math(answer)],
    }
}

fn conjugate_norm(rng: &mut Rng) -> Result<Question, CheckFailure> {
    let q = quat_src(small_quat(rng), 1);
    let pre = lets(&[("q", &q)]);
    let v = values(&pre, &["q*", "|q|²", "q⁻¹"])?;
    let checked = verify(
        &pre,
        &[
            eq("q*", &v[0]),
            eq("|q|²", &v[1]),
            eq("q⁻¹", &v[2]),
            "q q⁻¹ = 1".to_string(),
            "q q* = |q|²".to_string(),
        ],
    )?;
    Ok(Question {
        topic: Topic::ConjugateNorm,
        intro: vec![text("Let "), math(eq("q", &q)), text(". Compute:")],
        parts: vec![
            part(vec![text("the conjugate "), math("q*")], &eq("q*", &v[0])),
            part(
                vec![text("the squared norm "), math("|q|²")],
                &eq("|q|²", &v[1]),
            ),
            part(
                vec![text("the inverse "), math("q⁻¹ = q*/|q|²")],
                &eq("q⁻¹", &v[2]),
            ),
        ],
        checked,
    })
}

fn rotate(rng: &mut Rng) -> Result<Question, CheckFailure> {
    let half = rng.range(0, 3) == 0;
    let (c, n) = unit_quat(rng, half);
    let q = quat_src(c, n);
    let pv = [rng.range(-3, 3), rng.range(-3, 3), rng.range(-3, 3)];
    if pv == [0, 0, 0] {
        return Err(CheckFailure::Unpleasant("the zero vector"));
    }
    let p = format!("({}, {}, {}, 0)", pv[0], pv[1], pv[2]);
    let pre = lets(&[("q", &q), ("p", &p)]);
    let v = values(&pre, &["q p q*"])?;
    let checked = verify(
        &pre,
        &[
            eq("q p q*", &v[0]),
            "|q|² = 1".to_string(),
            "q p q* = (matrix(q) vector(p), 0)".to_string(),
        ],
    )?;
    Ok(Question {
        topic: Topic::Rotate,
        intro: vec![
            text("The unit quaternion "),
            math(eq("q", &q)),
            text(" rotates the vector "),
            math(format!("[{}, {}, {}]", pv[0], pv[1], pv[2])),
            text(", written as the pure quaternion "),
            math(eq("p", &p)),
            text("."),
        ],
        parts: vec![Part {
            ask: vec![
                text("Compute "),
                math("q p q*"),
                text(" and read off the rotated vector."),
            ],
            answer: vec![math(eq("q p q*", &v[0]))],
        }],
        checked,
    })
}

fn to_matrix(rng: &mut Rng) -> Result<Question, CheckFailure> {
    let half = rng.range(0, 3) == 0;
    let (c, n) = unit_quat(rng, half);
    let q = quat_src(c, n);
    let pre = lets(&[("q", &q)]);
    let v = values(&pre, &["matrix(q)"])?;
    let checked = verify(
        &pre,
        &[
            eq("matrix(q)", &v[0]),
            "matrix(q) matrix(q)^T = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]".to_string(),
            "det(matrix(q)) = 1".to_string(),
            "matrix(-q) = matrix(q)".to_string(),
        ],
    )?;
    Ok(Question {
        topic: Topic::ToMatrix,
        intro: vec![
            text("Let "),
            math(eq("q", &q)),
            text(", a unit quaternion."),
        ],
        parts: vec![Part {
            ask: vec![
                text("Write down the rotation matrix "),
                math("matrix(q)"),
                text(" of "),
                math("q"),
                text("."),
            ],
            answer: vec![Piece::Display(eq("matrix(q)", &v[0]))],
        }],
        checked,
    })
}

/// The sign of `q` that the key prints: `w > 0`, or for a half turn the largest component
/// positive (the one the robust extraction computes by a square root).
fn normalise(c: [i64; 4]) -> [i64; 4] {
    let lead = if c[3] != 0 {
        c[3]
    } else {
        let mut best = c[0];
        for x in &c[..3] {
            if x.abs() > best.abs() {
                best = *x;
            }
        }
        best
    };
    if lead < 0 {
        c.map(|x| -x)
    } else {
        c
    }
}

fn from_matrix(rng: &mut Rng, half_turn: bool) -> Result<Question, CheckFailure> {
    let (c, n) = unit_quat(rng, half_turn);
    let q = quat_src(normalise(c), n);
    let m = values(&lets(&[("q", &q)]), &["matrix(q)"])?.remove(0);
    let pre = lets(&[("M", &m)]);
    let mut claims = vec![
        eq(&format!("matrix({q})"), "M"),
        format!("quat_from_matrix_robust(M) = {q}"),
    ];
    let mut answer = vec![math(eq("q", &q)), text(", or its negative: ")];
    answer.push(math(eq("-q", &quat_src(normalise(c).map(|x| -x), n))));
    answer.push(text(" has the same matrix."));
    if half_turn {
        claims.push("trace(M) = -1".to_string());
        answer.push(text(" This is a half turn: the trace is −1, so "));
        answer.push(math("4 q_w² = 1 + trace(M) = 0"));
        answer.push(text(" and the lecture's formula, which divides by "));
        answer.push(math("4 q_w"));
        answer.push(text(
            ", cannot be used. Start from the largest diagonal entry instead (",
        ));
        answer.push(math("4 q_x² = 1 + m_11 - m_22 - m_33"));
        answer.push(text(" and its analogues)."));
    } else {
        claims.push(format!("quat_from_matrix(M) = {q}"));
        answer.push(text(" The lecture's formula applies, since "));
        answer.push(math("q_w ≠ 0"));
        answer.push(text("."));
    }
    let checked = verify(&pre, &claims)?;
    let ask_extra = if half_turn {
        " (Watch out: look at the trace first.)"
    } else {
        ""
    };
    Ok(Question {
        topic: Topic::FromMatrix,
        intro: vec![
            text("The rotation matrix"),
            Piece::Display(eq("M", &m)),
            text("is the matrix of a unit quaternion."),
        ],
        parts: vec![Part {
            ask: vec![
                text("Find a unit quaternion "),
                math("q"),
                text(" with "),
                math("matrix(q) = M"),
                text(&format!(".{ask_extra}")),
            ],
            answer,
        }],
        checked,
    })
}

fn compose(rng: &mut Rng) -> Result<Question, CheckFailure> {
    let half1 = rng.range(0, 2) == 0;
    let (c1, n1) = unit_quat(rng, half1);
    let half2 = rng.range(0, 2) == 0;
    let (c2, n2) = unit_quat(rng, half2);
    let (q1, q2) = (quat_src(c1, n1), quat_src(c2, n2));
    let pre = lets(&[("q1", &q1), ("q2", &q2)]);
    let v = values(&pre, &["q2 q1"])?;
    let checked = verify(
        &pre,
        &[
            eq("q2 q1", &v[0]),
            "matrix(q2 q1) = matrix(q2) matrix(q1)".to_string(),
            "|q2 q1|² = 1".to_string(),
        ],
    )?;
    Ok(Question {
        topic: Topic::Compose,
        intro: vec![
            text("A body is rotated first by "),
            math(eq("q1", &q1)),
            text(" and then by "),
            math(eq("q2", &q2)),
            text("."),
        ],
        parts: vec![Part {
            ask: vec![text(
                "Give the single unit quaternion of the combined rotation.",
            )],
            answer: vec![
                math(eq("q2 q1", &v[0])),
                text(" (the later rotation on the left, as with matrices: "),
                math("matrix(q2 q1) = matrix(q2) matrix(q1)"),
                text(")."),
            ],
        }],
        checked,
    })
}

fn euler(rng: &mut Rng) -> Result<Question, CheckFailure> {
    const RIGHT: [i64; 4] = [90, -90, 180, 0];
    const OTHER: [i64; 6] = [30, 45, 60, -30, -45, -60];
    let special = rng.range(0, 2) as usize;
    let mut angles = [0i64; 3];
    for (i, a) in angles.iter_mut().enumerate() {
        *a = if i == special {
            OTHER[rng.range(0, 5) as usize]
        } else {
            RIGHT[rng.range(0, 3) as usize]
        };
    }
    if angles.iter().filter(|a| **a == 0).count() > 1 {
        return Err(CheckFailure::Unpleasant("too many zero angles"));
    }
    let e = format!(
        "R_x({}°) R_y({}°) R_z({}°)",
        angles[0], angles[1], angles[2]
    );
    let v = values("", &[&e])?;
    let checked = verify("", &[eq(&e, &v[0]), format!("det({e}) = 1")])?;
    Ok(Question {
        topic: Topic::Euler,
        intro: vec![
            text("The x-y-z Euler angles "),
            math(format!("α = {}°", angles[0])),
            text(", "),
            math(format!("β = {}°", angles[1])),
            text(", "),
            math(format!("γ = {}°", angles[2])),
            text(" give the rotation "),
            math(&e),
            text("."),
        ],
        parts: vec![Part {
            ask: vec![text(
                "Multiply out the product of the three rotation matrices.",
            )],
            answer: vec![Piece::Display(eq(&e, &v[0]))],
        }],
        checked,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quadruples_are_pythagorean() {
        let qs = quadruples();
        assert!(qs.iter().any(|(q, n)| *q == [0, 1, 2, 2] && *n == 3));
        assert!(qs
            .iter()
            .all(|(q, n)| q.iter().map(|x| x * x).sum::<i64>() == n * n));
    }

    #[test]
    fn every_topic_generates_and_checks() {
        for t in Topic::ALL {
            let s = generate(&SheetOptions {
                topics: vec![t],
                count: 3,
                seed: 11,
            });
            assert!(s.is_ok(), "{t:?}: {s:?}");
        }
    }

    #[test]
    fn half_turns_appear_in_matrix_to_quaternion() {
        let s = generate(&SheetOptions {
            topics: vec![Topic::FromMatrix],
            count: 2,
            seed: 3,
        })
        .unwrap_or_else(|e| panic!("{e}"));
        assert!(s.questions[0].checked.iter().any(|c| c == "trace(M) = -1"));
    }

    #[test]
    fn bad_options_are_errors() {
        assert_eq!(
            generate(&SheetOptions {
                topics: vec![],
                count: 0,
                seed: 1
            }),
            Err(ExerciseError::BadCount(0))
        );
        assert!(matches!(
            Topic::parse_list(&["spin".to_string()]),
            Err(ExerciseError::UnknownTopic(_))
        ));
        assert_eq!(
            Topic::parse_list(&["rotate,euler".to_string()]),
            Ok(vec![Topic::Rotate, Topic::Euler])
        );
    }
}
