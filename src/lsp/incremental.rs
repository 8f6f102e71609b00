//! Checking after an edit only what the edit can affect.
//!
//! A claim, `show` or `figure` (a *unit*) depends on nothing but the statements above it that
//! set the scene: declarations, `let`s (which persist across sections), assumptions and
//! sections (`with` lines belong to their claim). So each unit is checked alone, in a reduced
//! text that keeps the scene-setting lines above it and the unit's own lines, every other line
//! left empty (so lines and columns are the document's); the scene-setting statements are
//! checked once more in a text of their own, every unit's lines empty. Each check is cached
//! under its whole reduced text and headings: an edit inside one unit changes that unit's text
//! alone, an edit of a `let` or an assumption the text of every unit below it.
//!
//! The pieces are put together as the full check would have them: each check contributes the
//! steps, syntax errors and warnings of its own lines; a warning that an assumption is unused
//! holds when no check that sees the assumption finds it used. A document without a claim or
//! `show` is checked whole. `tests/lsp.rs` compares the result with the full check after random
//! edits of the lecture's files.

use super::document::Doc;
use crate::check::{
    check_source_with_sections, Context, FileTrace, Item, Relation, Statement, StepTrace,
    SyntaxError, Warning,
};
use crate::lang::{ChainItem, StmtKind};
use std::collections::{HashMap, HashSet};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// The start of the warning that an assumption is not used (`check/warnings.rs`).
const UNUSED: &str = "this assumption is not used";

/// What one reduced check contributes.
#[derive(Clone, Debug, Default)]
struct Part {
    /// The steps of its own lines.
    steps: Vec<StepTrace>,
    /// The syntax errors of its own lines.
    syntax: Vec<SyntaxError>,
    /// The warnings of its own lines.
    warnings: Vec<Warning>,
    /// The warnings it finds on the scene-setting lines above its unit.
    above: Vec<Warning>,
    /// The scene-setting statements (of the check of those alone).
    context: Vec<Context>,
}

/// The key of a reduced check: its text and headings.
type Key = (String, Vec<(usize, String)>);

/// The cache of one document's reduced checks.
#[derive(Default)]
pub struct Incremental {
    cache: HashMap<Key, Part>,
    /// How many reduced checks the last [`Incremental::check`] ran (the rest came from the
    /// cache).
    pub last_checked: usize,
    /// How many reduced checks the last [`Incremental::check`] needed in all.
    pub last_units: usize,
}

/// The checker on a whole document, as `quatlab check` runs it; a panic becomes an internal
/// error on line 1 rather than the end of the server.
pub fn full_check(doc: &Doc) -> FileTrace {
    let text = &doc.text;
    guarded(
        1,
        || crate::driver::check_text(&doc.path, text, doc.kind),
        &doc.path,
    )
}

/// Runs a check, turning a panic into a trace with one internal error at `line`.
fn guarded(line: usize, f: impl FnOnce() -> FileTrace, path: &str) -> FileTrace {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(t) => t,
        Err(_) => {
            let message = "internal error: the checker failed on this statement (please report it)";
            let mut t = StepTrace::undecided(
                line,
                Relation::Failed(Statement::File),
                String::new(),
                String::new(),
            );
            t.message = message.to_string();
            FileTrace {
                path: path.to_string(),
                title: None,
                source: None,
                syntax_errors: Vec::new(),
                unreadable: None,
                items: vec![Item::Step(t)],
                context: Vec::new(),
                warnings: Vec::new(),
            }
        }
    }
}

/// The line ranges of the units of a document, in order, and whether any is a claim or `show`.
fn units(doc: &Doc) -> (Vec<(usize, usize)>, bool) {
    let mut out = Vec::new();
    let mut checked = false;
    for st in &doc.file.stmts {
        let mut last = doc.line_of(st.span.end.saturating_sub(1).max(st.span.start));
        match &st.kind {
            StmtKind::Claim(c) => {
                checked = true;
                for i in &c.items {
                    let l = match i {
                        ChainItem::Step(s) => s.line,
                        ChainItem::With(w) => w.line,
                        ChainItem::Invalid { line, .. } => *line,
                    };
                    last = last.max(l);
                }
            }
            StmtKind::Show(_) => checked = true,
            StmtKind::Figure(_) => {}
            _ => continue,
        }
        out.push((st.line, last.max(st.line)));
    }
    (out, checked)
}

impl Incremental {
    /// Checks `doc`, re-using the reduced checks whose text did not change. `cancelled` is
    /// asked before each reduced check: when it says so, the work stops and `None` is returned.
    pub fn check(&mut self, doc: &Doc, cancelled: &dyn Fn() -> bool) -> Option<FileTrace> {
        self.last_checked = 0;
        self.last_units = 1;
        let (units, checked) = units(doc);
        if !doc.has_proof || !checked {
            // Nothing to split: the file as a whole (its verdict on an empty proof included).
            self.last_checked = 1;
            return Some(full_check(doc));
        }
        let lines: Vec<&str> = doc.proof.split('\n').collect();
        let mut in_unit = vec![None; lines.len() + 2];
        for (k, &(a, b)) in units.iter().enumerate() {
            for slot in in_unit.iter_mut().take(b + 1).skip(a) {
                *slot = Some(k);
            }
        }
        let unit_of = |line: usize| in_unit.get(line).copied().flatten();
        // The scene-setting lines alone.
        let reduced = |keep: &dyn Fn(usize) -> bool| -> String {
            let mut s = String::with_capacity(doc.proof.len());
            for (i, l) in lines.iter().enumerate() {
                if i > 0 {
                    s.push('\n');
                }
                if keep(i + 1) {
                    s.push_str(l);
                }
            }
            s
        };
        let mut used: HashSet<Key> = HashSet::new();
        let ctx_key: Key = (reduced(&|l| unit_of(l).is_none()), doc.headings.clone());
        let ctx = self.part(
            doc,
            ctx_key,
            &mut used,
            cancelled,
            |l| unit_of(l).is_none(),
            0,
        )?;
        let mut parts = Vec::with_capacity(units.len());
        for (k, &(a, _)) in units.iter().enumerate() {
            // The scene above the unit, and the unit.
            let text = reduced(&|l| (l < a && unit_of(l).is_none()) || unit_of(l) == Some(k));
            let heads: Vec<(usize, String)> = doc
                .headings
                .iter()
                .filter(|(l, _)| *l < a)
                .cloned()
                .collect();
            let part = self.part(
                doc,
                (text, heads),
                &mut used,
                cancelled,
                |l| unit_of(l) == Some(k),
                a,
            )?;
            parts.push((a, part));
        }
        self.last_units = units.len() + 1;
        self.cache.retain(|k, _| used.contains(k));

        // Put the pieces together.
        let mut steps: Vec<StepTrace> = ctx.steps.clone();
        let mut syntax = ctx.syntax.clone();
        let mut warnings: Vec<Warning> = Vec::new();
        for w in &ctx.warnings {
            let holds = !w.message.starts_with(UNUSED)
                || parts
                    .iter()
                    .filter(|(a, _)| *a > w.line)
                    .all(|(_, p)| p.above.contains(w));
            if holds {
                warnings.push(w.clone());
            }
        }
        for (_, p) in &parts {
            steps.extend(p.steps.iter().cloned());
            syntax.extend(p.syntax.iter().cloned());
            warnings.extend(p.warnings.iter().cloned());
            // Warnings a unit finds above it other than unused assumptions (a rotation's
            // warning at a `let` it uses).
            for w in &p.above {
                if !w.message.starts_with(UNUSED) && !warnings.contains(w) {
                    warnings.push(w.clone());
                }
            }
        }
        warnings.extend(doc.prose_warnings.iter().cloned());
        steps.sort_by_key(|t| t.line);
        syntax.sort_by_key(|e| (e.line, e.column));
        warnings.sort_by_key(|w| (w.line, w.column));
        warnings.dedup();
        Some(FileTrace {
            path: doc.path.clone(),
            title: None,
            source: None,
            syntax_errors: syntax,
            unreadable: None,
            items: steps.into_iter().map(Item::Step).collect(),
            context: ctx.context.clone(),
            warnings,
        })
    }

    /// The part of one reduced check, from the cache or checked now: what it says about the
    /// lines `own` says are its own, and about the lines above `start`.
    fn part(
        &mut self,
        doc: &Doc,
        key: Key,
        used: &mut HashSet<Key>,
        cancelled: &dyn Fn() -> bool,
        own: impl Fn(usize) -> bool,
        start: usize,
    ) -> Option<Part> {
        if let Some(p) = self.cache.get(&key) {
            used.insert(key);
            return Some(p.clone());
        }
        if cancelled() {
            return None;
        }
        self.last_checked += 1;
        let t = guarded(
            start.max(1),
            || check_source_with_sections(&doc.path, &key.0, &key.1),
            &doc.path,
        );
        let mut p = Part {
            context: t.context,
            ..Part::default()
        };
        for it in t.items {
            let Item::Step(s) = it else { continue };
            let file_verdict = s.relation == Relation::Failed(Statement::File);
            // The reduced text of the scene alone has nothing to check; the document has.
            let internal = file_verdict && s.message.starts_with("internal error");
            if (own(s.line) && !file_verdict) || internal {
                p.steps.push(s);
            }
        }
        p.syntax = t
            .syntax_errors
            .into_iter()
            .filter(|e| own(e.line))
            .collect();
        for w in t.warnings {
            if own(w.line) {
                p.warnings.push(w);
            } else if w.line < start {
                p.above.push(w);
            }
        }
        self.cache.insert(key.clone(), p.clone());
        used.insert(key);
        Some(p)
    }
}
