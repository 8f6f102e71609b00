//! The layout of what a file states: the sentence of a statement that sets the scene, and
//! each step (its verdict, reason, witness, hints and values), mistake and `show`, typeset
//! from the syntax the trace carries.

use super::*;

impl FileLayout<'_> {
    pub(super) fn context_sentence(
        &self,
        c: &Context,
        units: &[(&Option<Formula>, &str)],
    ) -> Vec<Inline> {
        let mut out = vec![];
        match &c.kind {
            ContextKind::Declare { keyword, names } => {
                out.push(text("Let "));
                push_names(&mut out, names);
                let article = if keyword.starts_with(['a', 'e', 'i', 'o', 'u']) {
                    "an"
                } else {
                    "a"
                };
                out.push(text(if names.len() == 1 {
                    format!(" be {article} {keyword}")
                } else {
                    format!(" be {keyword}s")
                }));
                for (n, (f, u)) in units.iter().enumerate() {
                    out.push(text(if n == 0 { " with " } else { " and " }));
                    out.push(context_math(f, u));
                }
                if !units.is_empty() {
                    out.push(text(self.scope(c.line)));
                }
                out.push(text("."));
            }
            ContextKind::Let { formula, .. } => {
                out.push(text("Let "));
                out.push(Inline::Math(formula_node(formula)));
                out.push(text("."));
            }
            ContextKind::Assume {
                condition,
                what,
                formula,
            } => {
                out.push(text(match what {
                    AssumeKind::Subst => "Take ",
                    _ => "Assume ",
                }));
                out.push(context_math(formula, condition));
                out.push(text(format!("{}.", self.scope(c.line))));
            }
            ContextKind::With {
                substitutions,
                formulas,
            } => out = with_sentence(substitutions, formulas),
            ContextKind::Section { title } => out.push(text(title)),
        }
        if self.edition == Edition::Instructor {
            out.insert(0, Inline::Num(format!("{}", c.line)));
            out.insert(1, text(" "));
        }
        out
    }

    /// A common mistake, set apart in its place: the step, the explanation, and the step that
    /// corrects it, when the chain has one. The student edition speaks of it without the
    /// checker's words.
    pub(super) fn mistake(&self, s: &StepTrace) -> Block {
        let mut blocks = vec![Block::Para(vec![Inline::Strong(vec![text(
            "A common mistake",
        )])])];
        let mut st = self.step(s);
        st.lhs = Some(side(&s.lhs.expr, &s.lhs));
        blocks.push(Block::Step(st));
        if let Some(c) = correction(self.trace, s) {
            if let Some(rel) = c.relation.rel() {
                let mut head = vec![text("Instead")];
                if self.edition == Edition::Instructor {
                    head.push(text(format!(" (line {})", c.line)));
                }
                head.push(text(":"));
                blocks.push(Block::Para(head));
                blocks.push(Block::Display(step_relation(c, rel)));
            }
        }
        Block::Group {
            kind: GroupKind::Mistake,
            id: None,
            blocks,
        }
    }

    pub(super) fn step(&self, s: &StepTrace) -> StepRow {
        let instructor = self.edition == Edition::Instructor;
        let mistake = is_mistake(s);
        let verdict = vec![match (mistake, instructor) {
            // A common mistake shown on purpose: no checker vocabulary for students.
            (true, false) => Inline::Mark {
                tone: Tone::Mistake,
                mark: "✗".into(),
                words: "wrong".into(),
            },
            (true, true) => Inline::Mark {
                tone: Tone::Mistake,
                mark: "✗".into(),
                words: "mistake: refuted, as the file says".into(),
            },
            _ if s.mistake.is_some() && s.verdict == Verdict::ErratumHolds => Inline::Mark {
                tone: Tone::Bad,
                mark: "!".into(),
                words: "marked mistake, but the step holds".into(),
            },
            _ => mark_in(s.verdict, self.edition),
        }];
        let mut reason = Vec::new();
        if let Some(b) = &s.by {
            reason.push(text("by "));
            reason.extend(note_inlines(b));
        }
        laws_reason(&mut reason, s);
        let mut notes = Vec::new();
        if let Some(e) = &s.erratum {
            let mut n = vec![text("Erratum: ")];
            n.extend(note_sentence(e));
            notes.push(n);
        }
        if let Some(e) = &s.mistake {
            // The block's heading names a confirmed mistake; one that holds says what it is.
            let mut n = if mistake {
                Vec::new()
            } else {
                vec![text("Mistake: ")]
            };
            n.extend(note_sentence(e));
            notes.push(n);
        }
        // An erratum's own note explains it to students; the checker's message (which speaks
        // of the witness) is for the instructor, and for every failing step.
        let explain = s.verdict.is_failure() || (instructor && s.verdict != Verdict::Verified);
        if explain && !s.message.is_empty() {
            notes.push(vec![text(sentence(&elide_long_numbers(&s.message)))]);
        }
        for c in &s.side_conditions {
            // A condition may carry words after its formula ("…, in the branch where …").
            let mut n = vec![text("Provided ")];
            match &c.words {
                Some(rest) => {
                    let f = c.text.split_once(", ").map_or(c.text.as_str(), |(f, _)| f);
                    n.push(value_math(&c.math, f));
                    n.push(text(format!(", {rest}")));
                }
                None => n.push(value_math(&c.math, &c.text)),
            }
            n.push(text(if c.assumed { ", as assumed." } else { "." }));
            notes.push(n);
        }
        // A common mistake is explained in the author's words; the checker's hints about it
        // are for the instructor.
        for h in s.hints.iter().filter(|_| instructor || !mistake) {
            notes.push(hint_note(h, self.edition));
        }
        let mut rows = Vec::new();
        if instructor {
            if !s.across.is_empty() {
                let lines: Vec<String> = s.across.iter().map(|l| l.to_string()).collect();
                rows.push((
                    "checked".into(),
                    vec![text(format!(
                        "against line {}, across failed line {}",
                        s.against_line,
                        lines.join(", ")
                    ))],
                ));
            }
            if let Some(w) = &s.witness {
                let mut at = Vec::new();
                for (n, (k, v)) in w.point.iter().enumerate() {
                    if n > 0 {
                        at.push(text(", "));
                    }
                    // The engine's coordinates and exact values, as the trace typesets them.
                    let (km, vm) = w.math.point.get(n).cloned().unwrap_or_default();
                    at.push(Inline::Math(Node::Row(vec![
                        value_node(&km, k),
                        Node::Rel(Rel::Eq),
                        value_node(&vm, v),
                    ])));
                }
                if at.is_empty() {
                    at.push(text("no free symbols"));
                }
                rows.push(("witness".into(), at));
                rows.push((
                    "left side there".into(),
                    vec![value_math(&w.math.lhs, &w.lhs)],
                ));
                rows.push((
                    "right side there".into(),
                    vec![value_math(&w.math.rhs, &w.rhs)],
                ));
                rows.push((
                    "residual (left − right)".into(),
                    vec![value_math(&w.math.residual, &w.residual)],
                ));
            }
            for (n, h) in s.hints.iter().enumerate() {
                let label = match s.hints.len() {
                    1 => "step of the hint".to_string(),
                    _ => format!("step of hint {}", n + 1),
                };
                rows.push((label, hint_step(h)));
            }
            if let Some(r) = &s.recovery {
                rows.push(("recovery".into(), vec![text(sentence(r))]));
            }
            if let Some(f) = &s.float {
                rows.push(("f64 left side".into(), vec![Inline::Num(f.lhs.clone())]));
                rows.push(("f64 right side".into(), vec![Inline::Num(f.rhs.clone())]));
                rows.push(("|difference|".into(), vec![Inline::Num(fmt_diff(f.diff))]));
            }
        }
        let detail = (!rows.is_empty()).then(|| Detail {
            summary: match &s.float {
                Some(f) => format!("f64 at the {} point", f.at.name()),
                None => "details".into(),
            } + if s.witness.is_some() { ", witness" } else { "" },
            rows,
        });
        let (formula, code) = match s.relation.rel() {
            Some(rel) => (
                Some(Node::Row(vec![Node::Rel(rel), side(&s.rhs.expr, &s.rhs)])),
                None,
            ),
            None => (None, Some(format!("{} {}", s.relation, s.lhs))),
        };
        StepRow {
            id: anchor(self.file, s.line),
            line: instructor.then_some(s.line),
            lhs: None,
            tone: if mistake {
                Tone::Mistake
            } else {
                tone(s.verdict)
            },
            formula,
            code,
            verdict,
            reason,
            notes,
            diagnostic: s
                .diagnostic
                .as_ref()
                .map(|d| d.to_string().trim_end().to_string()),
            detail,
        }
    }

    pub(super) fn show(&self, s: &ShowTrace) -> Block {
        let mut head = Vec::new();
        if self.edition == Edition::Instructor {
            head.push(Inline::Num(format!("{}", s.line)));
            head.push(text(" "));
        }
        head.push(Inline::Strong(vec![text("Value:")]));
        let mut blocks = vec![
            Block::Para(head),
            Block::Display(Node::Row(vec![
                side(&s.parsed, &s.expr),
                Node::Rel(Rel::Eq),
                value_node(&s.exact_math, &s.exact),
            ])),
        ];
        if let (Edition::Instructor, Some(f)) = (self.edition, &s.float) {
            let mut rows = vec![("f64".to_string(), vec![Inline::Num(f.clone())])];
            let summary = match &s.float_error {
                Some(e) => {
                    rows.push(("f64 − exact".into(), vec![Inline::Num(e.clone())]));
                    "f64 value"
                }
                None => "f64 at the sample point",
            };
            blocks.push(Block::Detail(Detail {
                summary: summary.into(),
                rows,
            }));
        }
        Block::Group {
            kind: GroupKind::Show,
            id: None,
            blocks,
        }
    }
}

/// A value the engine printed (an exact value, a witness coordinate, a side condition),
/// typeset from the syntax the trace carries for it ([`ValueMath`]); `text`, what the engine
/// printed, is shown as upright text when it is not a formula. Numbers of more than
/// [`crate::check::MAX_SHOWN_DIGITS`] digits are elided as in the text report.
fn value_node(m: &ValueMath, text: &str) -> Node {
    match &m.0 {
        Some(f) => elided(formula_node(f)),
        None => Node::Text(elide_long_numbers(text).into_owned()),
    }
}

fn value_math(m: &ValueMath, text: &str) -> Inline {
    Inline::Math(value_node(m, text))
}

/// A layout with every number of more than [`crate::check::MAX_SHOWN_DIGITS`] digits elided
/// (`1234…5678 (45 digits)`, as upright text).
fn elided(n: Node) -> Node {
    let b = |n: Box<Node>| Box::new(elided(*n));
    match n {
        Node::Num(s) => match elide_long_numbers(&s) {
            std::borrow::Cow::Owned(e) => Node::Text(e),
            std::borrow::Cow::Borrowed(_) => Node::Num(s),
        },
        Node::Text(s) => Node::Text(elide_long_numbers(&s).into_owned()),
        Node::Apply { head, arg } => Node::Apply {
            head: b(head),
            arg: b(arg),
        },
        Node::Row(v) => Node::Row(v.into_iter().map(elided).collect()),
        Node::Fenced { open, close, inner } => Node::Fenced {
            open,
            close,
            inner: b(inner),
        },
        Node::Frac(x, y) => Node::Frac(b(x), b(y)),
        Node::Sqrt(x) => Node::Sqrt(b(x)),
        Node::Sup(x, y) => Node::Sup(b(x), b(y)),
        Node::Sub(x, y) => Node::Sub(b(x), b(y)),
        Node::Matrix(rows) => Node::Matrix(
            rows.into_iter()
                .map(|r| r.into_iter().map(elided).collect())
                .collect(),
        ),
        other => other,
    }
}

/// A hint as a sentence, in the words the reports use, with the expressions it names
/// typeset. The student edition leaves out where in the file a slip is; an assumption the
/// rewritten step needs is named as mathematics rather than as an `assume` statement.
fn hint_note(h: &Hint, edition: Edition) -> Vec<Inline> {
    let mut out: Vec<Inline> = vec![text("Hint: ")];
    let words = |out: &mut Vec<Inline>, w: &str| match out.last_mut() {
        Some(Inline::Text(t)) => t.push_str(w),
        _ => out.push(text(w)),
    };
    for (n, p) in h.kind.phrases().into_iter().enumerate() {
        match p {
            // A hint starts with English words: its first letter is a capital.
            Phrase::Words(w) if n == 0 => {
                let mut c = w.chars();
                let first: String = c.next().into_iter().flat_map(char::to_uppercase).collect();
                words(&mut out, &(first + c.as_str()));
            }
            Phrase::Words(w) => words(&mut out, &w),
            Phrase::Expr { expr, .. } => out.push(Inline::Math(node(&expr))),
            Phrase::Term { sign, term } => {
                let sign = if sign == "-" { "−" } else { sign };
                out.push(Inline::Math(Node::Row(vec![
                    Node::Op(sign.to_string()),
                    node(&term),
                ])));
            }
            Phrase::Formula { formula, .. } => out.push(Inline::Math(formula_node(&formula))),
            Phrase::Assume(f) => {
                words(&mut out, "the assumption ");
                out.push(Inline::Math(formula_node(&f)));
            }
            Phrase::Sequence(s) => words(&mut out, &format!("\"{s}\"")),
            Phrase::Location { line, column } => {
                if edition == Edition::Instructor {
                    words(&mut out, &format!(" (line {line}, column {column})"));
                }
            }
        }
    }
    match out.last_mut() {
        Some(Inline::Text(t)) if t.trim_end().ends_with(['.', '!', '?', ':']) => {}
        Some(Inline::Text(t)) => t.push('.'),
        _ => out.push(text(".")),
    }
    out
}

/// A hint's rewritten step, typeset: `lhs = rhs`, and the assumption it needs.
fn hint_step(h: &Hint) -> Vec<Inline> {
    let r = &h.rewrite;
    let mut out = vec![Inline::Math(Node::Row(vec![
        node(&r.lhs),
        Node::Rel(Rel::Eq),
        node(&r.rhs),
    ]))];
    if let Some(a) = &r.assume {
        out.push(text(" assuming "));
        out.push(Inline::Math(formula_node(a)));
    }
    out
}

/// A step's relation `lhs REL rhs`, from the sides' syntax.
fn step_relation(s: &StepTrace, rel: Rel) -> Node {
    Node::Row(vec![
        side(&s.lhs.expr, &s.lhs),
        Node::Rel(rel),
        side(&s.rhs.expr, &s.rhs),
    ])
}

/// A scene-setting formula of the file (typeset from its syntax), or its text as written
/// when the trace carries none.
fn context_math(f: &Option<Formula>, src: &str) -> Inline {
    Inline::Math(match f {
        Some(f) => formula_node(f),
        None => Node::Text(src.to_string()),
    })
}

fn push_names(out: &mut Vec<Inline>, names: &[String]) {
    for (n, name) in names.iter().enumerate() {
        if n > 0 {
            out.push(text(if n + 1 == names.len() { " and " } else { ", " }));
        }
        out.push(Inline::Math(name_node(name)));
    }
}

/// The text of a note (`by`, `erratum`, `mistake`) as inline content, its `$…$` typeset.
/// The laws of the algebra a step was decided by (`crate::laws`), after the author's `by`:
/// "by the laws: conjugation reverses products, applied 15 times".
fn laws_reason(reason: &mut Vec<Inline>, s: &StepTrace) {
    if s.laws.is_empty() {
        return;
    }
    let laws: Vec<String> = s.laws.iter().map(|l| l.text()).collect();
    let lead = if reason.is_empty() {
        "by the laws: "
    } else {
        "; by the laws: "
    };
    reason.push(text(format!("{lead}{}", laws.join("; "))));
}
