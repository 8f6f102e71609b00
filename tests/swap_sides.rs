//! Swapping the sides of a step never changes its verdict: for every one-step claim in
//! `tests/data`, `proofs/`, `examples/` and `docs/reference.md`, the claim `B REL' A` (with
//! `REL'` the mirror of `REL`: `<` for `>`, `≤` for `≥`, and `=`, `≠`, `~` themselves) gets the
//! verdict `A REL B` gets; where there is a witness, it is the same point with the two sides'
//! values exchanged; and an error is the same kind of error.
//!
//! A square root that the roots already in use determine (`√(x y)`, `√x`, then `√y`) was an
//! error one way round and verified the other; it is mended (the radicands whose roots a
//! statement takes are non-negative wherever its values are real, so the tower refines by
//! them, `exact/ctx/tower.rs`), and no verdict differs.
//!
//! The witness is compared for every step that has one: a point draws its values in an order
//! of names (`exact/point.rs`, and the natural candidates of `check/candidates.rs` are combined
//! in that order), never in the order its generators arose in, which is the order of the
//! sides; so `p q = q p` swapped is refuted at the same point. The witness lists its
//! coordinates in the order the generators arose, so coordinates are compared as a set. The
//! unknown signs `σ₁, σ₂, …` are numbered in the order they are met and take the actual signs
//! at the point, so they are left out of the comparison; values are compared as exact text, or
//! as the `f64` values at the witness where the tower met its radicals in another order
//! (`√2 + √3` then reads `√3 + √2`).
//!
//! Each file is rewritten in its text: the two sides' source ranges exchanged and the relation
//! mirrored; a rewritten claim is used only where it parses back to the swapped sides (so the
//! test never compares a claim that was not the mirror image). Files are checked whole, so
//! assumptions, `let`s and sections are the same in both. Chains (`claim a = b = c`) are not
//! swapped: a chain's steps share their sides with their neighbours, so the mirror of one step
//! is a different chain. Claims written over several lines are not swapped either (their
//! steps are reported at another line); both are counted as skipped.

use quatlab::check::{StepTrace, Verdict};
use quatlab::driver::check_path;
use quatlab::lang::ast::{ChainItem, Rel, StmtKind};
use quatlab::lang::{parse, to_source};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The files whose claims are swapped: every proof file and literate document of `tests/data`,
/// `proofs/` and `examples/`, and the reference.
fn files() -> Vec<PathBuf> {
    let mut out = vec![root().join("docs/reference.md")];
    let mut dirs = vec![
        root().join("tests/data"),
        root().join("proofs"),
        root().join("examples"),
    ];
    while let Some(d) = dirs.pop() {
        let Ok(rd) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in rd.flatten() {
            let p = e.path();
            if p.is_dir() {
                dirs.push(p);
            } else if matches!(
                p.extension().and_then(|x| x.to_str()),
                Some("proof") | Some("md")
            ) {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

fn mirror(r: Rel) -> Rel {
    match r {
        Rel::Eq => Rel::Eq,
        Rel::Ne => Rel::Ne,
        Rel::Sim => Rel::Sim,
        Rel::Lt => Rel::Gt,
        Rel::Le => Rel::Ge,
        Rel::Gt => Rel::Lt,
        Rel::Ge => Rel::Le,
    }
}

/// The proof text of `src`: a literate document's `quatlab` blocks, everything else blanked
/// byte for byte (so spans are the document's), or a proof file itself.
fn proof_text(path: &Path, src: &str) -> String {
    if path.extension().and_then(|x| x.to_str()) != Some("md") {
        return src.to_string();
    }
    let mut bytes = Vec::with_capacity(src.len());
    let mut inside = false;
    for line in src.split_inclusive('\n') {
        let fence = line.trim_start().starts_with("```");
        let keep = inside && !fence;
        if fence {
            inside = !inside && line.trim_start().trim_start_matches('`').trim() == "quatlab";
        }
        if keep {
            bytes.extend_from_slice(line.as_bytes());
        } else {
            bytes.extend(line.bytes().map(|b| if b == b'\n' { b'\n' } else { b' ' }));
        }
    }
    // Only ASCII bytes were replaced, by ASCII: the text is still UTF-8.
    String::from_utf8(bytes).unwrap_or_default()
}

/// One swapped claim: its line, and the relation it had.
struct Swap {
    line: usize,
}

/// The claims not swapped, and why.
#[derive(Default)]
struct Skipped {
    /// Claims of a file with syntax errors (its statements are not all there to swap).
    syntax: usize,
    /// Chains of more than one step.
    chains: usize,
    /// Claims written over several lines, or whose rewriting does not parse back.
    layout: usize,
    /// Claims the checker does not report (a `quatlab` block inside an example of a
    /// document's source).
    unreported: usize,
}

/// `src` with every one-step claim of its proof text swapped, and the lines swapped.
fn swapped(path: &Path, src: &str, skipped: &mut Skipped) -> (String, Vec<Swap>) {
    let text = proof_text(path, src);
    let (file, diags) = parse(&text);
    if !diags.is_empty() {
        skipped.syntax += file
            .stmts
            .iter()
            .filter(|s| matches!(s.kind, StmtKind::Claim(_)))
            .count();
        return (src.to_string(), Vec::new());
    }
    // Replacements `(start, end, new text)`, applied from the end.
    let mut edits: Vec<(usize, usize, String)> = Vec::new();
    let mut swaps = Vec::new();
    for st in &file.stmts {
        let StmtKind::Claim(c) = &st.kind else {
            continue;
        };
        let [ChainItem::Step(s)] = c.items.as_slice() else {
            skipped.chains += 1;
            continue;
        };
        let (a, b) = (c.first.span, s.expr.span);
        let (Some(at), Some(bt), Some(_)) = (
            src.get(a.start..a.end),
            src.get(b.start..b.end),
            src.get(s.rel_span.start..s.rel_span.end),
        ) else {
            continue;
        };
        // The claim's own text, rewritten, must parse back to the swapped sides.
        let Some(claim_text) = src.get(a.start..b.end) else {
            continue;
        };
        let rel = mirror(s.rel).as_str();
        let middle = src.get(a.end..s.rel_span.start).unwrap_or("");
        let after_rel = src.get(s.rel_span.end..b.start).unwrap_or("");
        let new = format!("{bt}{middle}{rel}{after_rel}{at}");
        // The whole statement, rewritten, must parse back to the swapped sides.
        let (Some(head), Some(tail)) = (
            src.get(st.span.start..a.start),
            src.get(b.end..st.span.end.max(b.end)),
        ) else {
            continue;
        };
        let probe = format!("{head}{new}{tail}\n");
        let (pf, pd) = parse(&probe);
        let ok = pd.is_empty()
            && matches!(pf.stmts.first().map(|s| &s.kind), Some(StmtKind::Claim(pc))
                if to_source(&pc.first) == to_source(&s.expr)
                    && matches!(pc.items.as_slice(), [ChainItem::Step(ps)]
                        if ps.rel == mirror(s.rel) && to_source(&ps.expr) == to_source(&c.first)));
        if !ok || claim_text.contains('\n') {
            skipped.layout += 1;
            continue;
        }
        edits.push((a.start, b.end, new));
        swaps.push(Swap { line: s.line });
    }
    let mut out = src.to_string();
    edits.sort_by_key(|e| std::cmp::Reverse(e.0));
    for (s, e, t) in edits {
        out.replace_range(s..e, &t);
    }
    (out, swaps)
}

fn step_at(steps: &[&StepTrace], line: usize) -> Option<StepTrace> {
    steps.iter().find(|s| s.line == line).map(|s| (*s).clone())
}

/// The kind of an error: the first words of its message without those that carry a value (a
/// number, an angle, a root, a name in backticks) or name a side, which the order of the sides
/// may change (the first angle a statement meets is the one its message names, a type error
/// names the left side's kind first).
fn error_kind(message: &str) -> String {
    message
        .split_whitespace()
        .filter(|w| {
            !w.chars()
                .any(|c| c.is_ascii_digit() || matches!(c, '√' | '°' | '`' | 'π' | 'σ'))
        })
        .filter(|w| !matches!(*w, "left" | "right"))
        .take(5)
        .collect::<Vec<_>>()
        .join(" ")
}

/// A witness's coordinates without the unknown signs: `σ₁, σ₂, …` are numbered in the order
/// the roots they stand for are met, and their values are the actual signs at the point, so
/// the point is the same when the other coordinates are.
fn coordinates(p: &[(String, String)]) -> Vec<(String, String)> {
    let mut p: Vec<(String, String)> = p
        .iter()
        .filter(|(n, _)| !n.starts_with('σ'))
        .cloned()
        .collect();
    p.sort();
    p
}

/// What one file's swapped claims gave.
#[derive(Default)]
struct Outcome {
    compared: usize,
    witnesses: usize,
    per_verdict: Vec<(Verdict, usize)>,
    failures: Vec<String>,
    skipped: Skipped,
}

fn compare_file(path: &Path, dir: &Path) -> Outcome {
    let mut o = Outcome::default();
    let Ok(src) = std::fs::read_to_string(path) else {
        return o;
    };
    let (new, swaps) = swapped(path, &src, &mut o.skipped);
    if swaps.is_empty() {
        return o;
    }
    let name = path
        .strip_prefix(root())
        .unwrap_or(path)
        .to_string_lossy()
        .replace('/', "_");
    let out = dir.join(&name);
    std::fs::write(&out, &new).unwrap_or_else(|e| panic!("{e}"));
    // As in the data-driven tests: the work and memory limits are deterministic, the clock is
    // not, so the time limit is raised.
    let limits = quatlab::budget::Limits {
        max_time: std::time::Duration::from_secs(120),
        ..quatlab::budget::limits()
    };
    let before = quatlab::budget::with_limits(limits, || check_path(path));
    let after = quatlab::budget::with_limits(limits, || check_path(&out));
    let b: Vec<&StepTrace> = before.steps().collect();
    let a: Vec<&StepTrace> = after.steps().collect();
    let at = |line: usize| {
        format!(
            "{}:{line}",
            path.strip_prefix(root()).unwrap_or(path).display()
        )
    };
    for sw in &swaps {
        let Some(x) = step_at(&b, sw.line) else {
            // Not a step the checker reports (a block inside an example of a document).
            o.skipped.unreported += 1;
            continue;
        };
        let Some(y) = step_at(&a, sw.line) else {
            o.failures
                .push(format!("{}: the swapped step is missing", at(sw.line)));
            continue;
        };
        o.compared += 1;
        match o.per_verdict.iter_mut().find(|(v, _)| *v == x.verdict) {
            Some((_, n)) => *n += 1,
            None => o.per_verdict.push((x.verdict, 1)),
        }
        if x.verdict != y.verdict {
            o.failures.push(format!(
                "{}: {:?} as written ({}), {:?} swapped ({})",
                at(sw.line),
                x.verdict,
                x.message,
                y.verdict,
                y.message
            ));
            continue;
        }
        if x.verdict == Verdict::Error && error_kind(&x.message) != error_kind(&y.message) {
            o.failures.push(format!(
                "{}: another error swapped: `{}` as written, `{}` swapped",
                at(sw.line),
                x.message,
                y.message
            ));
            continue;
        }
        match (&x.witness, &y.witness) {
            (Some(wx), Some(wy)) => {
                o.witnesses += 1;
                // The values exchanged: as exact text, or (where the tower met its radicals
                // in another order, so that `√2 + √3` reads `√3 + √2`) as the `f64` values at
                // the witness.
                let exchanged = (wx.lhs == wy.rhs && wx.rhs == wy.lhs)
                    || matches!((&x.float, &y.float), (Some(fx), Some(fy))
                        if fx.lhs == fy.rhs && fx.rhs == fy.lhs);
                if coordinates(&wx.point) != coordinates(&wy.point) || !exchanged {
                    o.failures.push(format!(
                        "{}: the witness is not the same point with the sides exchanged: {:?} lhs {} rhs {}, swapped {:?} lhs {} rhs {}",
                        at(sw.line),
                        wx.point,
                        wx.lhs,
                        wx.rhs,
                        wy.point,
                        wy.lhs,
                        wy.rhs
                    ));
                }
            }
            (None, None) => {}
            _ => o
                .failures
                .push(format!("{}: a witness on one side only", at(sw.line))),
        }
    }
    o
}

#[test]
fn swapping_the_sides_of_a_step_never_changes_its_verdict() {
    use rayon::prelude::*;
    let dir = root().join("target/tmp/swap_sides");
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
    let files = files();
    // One file per task, as `quatlab check` does (a file's contexts never leave its thread).
    let outcomes: Vec<Outcome> = files.par_iter().map(|p| compare_file(p, &dir)).collect();
    let mut total = Outcome::default();
    for o in outcomes {
        total.compared += o.compared;
        total.witnesses += o.witnesses;
        total.failures.extend(o.failures);
        total.skipped.syntax += o.skipped.syntax;
        total.skipped.chains += o.skipped.chains;
        total.skipped.layout += o.skipped.layout;
        total.skipped.unreported += o.skipped.unreported;
        for (v, n) in o.per_verdict {
            match total.per_verdict.iter_mut().find(|(w, _)| *w == v) {
                Some((_, m)) => *m += n,
                None => total.per_verdict.push((v, n)),
            }
        }
    }
    total.per_verdict.sort_by_key(|(v, _)| format!("{v:?}"));
    println!(
        "{} files, {} one-step claims swapped ({}), {} witnesses compared; not swapped: {} chains, {} claims over several lines or not parsing back, {} claims of files with syntax errors, {} claims in examples of a document's source",
        files.len(),
        total.compared,
        total
            .per_verdict
            .iter()
            .map(|(v, n)| format!("{n} {v:?}"))
            .collect::<Vec<_>>()
            .join(", "),
        total.witnesses,
        total.skipped.chains,
        total.skipped.layout,
        total.skipped.syntax,
        total.skipped.unreported,
    );
    let mut failures = total.failures;
    assert!(
        total.compared > 1000,
        "only {} steps were swapped",
        total.compared
    );
    assert!(
        total.witnesses > 100,
        "only {} witnesses compared",
        total.witnesses
    );
    failures.sort();
    assert!(
        failures.is_empty(),
        "{} of {} swapped steps differ:\n{}",
        failures.len(),
        total.compared,
        failures.join("\n")
    );
    // The swapped steps are not all verified ones: refutations, errata and errors are swapped
    // too.
    for v in [
        Verdict::Verified,
        Verdict::Refuted,
        Verdict::Erratum,
        Verdict::Error,
    ] {
        assert!(
            total.per_verdict.iter().any(|(w, _)| *w == v),
            "no {v:?} step was swapped"
        );
    }
}
