//! Checking after an edit only what the edit can affect.
//!
//! A claim, `show` or `figure` (a *unit*) depends on nothing but the statements above it that
//! set the scene: declarations, `let`s (which persist across sections), assumptions and
//! sections (`with` lines belong to their claim). So each unit is checked alone, in a reduced
//! text that keeps the scene-setting lines above it and the unit's own lines, every other line
//! left empty (so lines and columns are the document's); the scene-setting statements are
//! checked once more in a text of their own, every unit's lines empty. Blank lines and comment
//! lines say nothing (the parser skips them, inside a chain too), so they are left empty as well.
//!
//! Each check is cached under what it says, not where: the kept lines above the unit, the
//! unit's kept lines and the headings (each with the number of kept lines above it). An edit
//! inside one unit changes that unit's key alone, an edit of a `let` or an assumption the key of
//! every unit below it; a line inserted or deleted above a unit changes no key, and the unit's
//! cached result is moved to the lines' new places (`shift.rs`), not checked again.
//!
//! The pieces are put together as the full check would have them: each check contributes the
//! steps, syntax errors and warnings of its own lines; a warning that an assumption is unused
//! holds when no check that sees the assumption finds it used. A document without a claim or
//! `show` is checked whole. `tests/lsp.rs` compares the result with the full check after random
//! edits of the lecture's files (lines inserted and deleted above checked statements among them).

use super::document::Doc;
use super::shift::LineMap;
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
    /// The lines of the document it was checked at: its kept lines and headings, ascending
    /// (those of the key, in its order).
    at: Vec<usize>,
}

/// The key of a reduced check, which says nothing of where its lines are: the kept lines above
/// the unit and the unit's kept lines, each set joined by newlines (a line holds none), and
/// the headings, each with the number of kept lines above it.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
struct Key {
    scene: String,
    unit: String,
    headings: Vec<(usize, String)>,
}

/// A key with the places of its lines in the document: its kept lines and headings, ascending,
/// and the headings with their lines, as the checker takes them.
struct Keyed {
    key: Key,
    at: Vec<usize>,
    headings: Vec<(usize, String)>,
}

/// Whether a line says nothing to the checker: blank, or a comment (the lexer skips a `#` to
/// the end of the line, and a line without tokens neither opens nor closes a statement).
fn transparent(line: &str) -> bool {
    let t = line.trim();
    t.is_empty() || t.starts_with('#')
}

/// The cache of one document's reduced checks.
#[derive(Default)]
pub struct Incremental {
    cache: HashMap<Key, Part>,
    /// How many reduced checks the last [`Incremental::check`] ran (the rest came from the
    /// cache).
    pub last_checked: usize,
    /// How many reduced checks the last [`Incremental::check`] needed in all.
    pub last_units: usize,
    /// How many of those came from the cache moved to other lines (lines were inserted or
    /// deleted above them).
    pub last_moved: usize,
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
            t.message = message.to_string().into();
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
    /// Checks `doc`, re-using the reduced checks whose key did not change. `cancelled` is
    /// asked before each reduced check: when it says so, the work stops and `None` is returned.
    pub fn check(&mut self, doc: &Doc, cancelled: &dyn Fn() -> bool) -> Option<FileTrace> {
        self.last_checked = 0;
        self.last_moved = 0;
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
        let said: Vec<bool> = lines.iter().map(|l| !transparent(l)).collect();
        let kept = |line: usize| line >= 1 && said.get(line - 1).copied().unwrap_or(false);
        // The key and the places of the lines `keep` keeps (those `unit` says are the unit's
        // after the others), with the headings above `below`.
        let key_of =
            |keep: &dyn Fn(usize) -> bool, unit: &dyn Fn(usize) -> bool, below: usize| -> Keyed {
                let (mut scene, mut own) = (String::new(), String::new());
                let mut at = Vec::new();
                let mut heads = doc.headings.iter().filter(|(l, _)| *l < below).peekable();
                let mut headings = Vec::new();
                let mut placed = Vec::new();
                let mut count = 0;
                for (i, l) in lines.iter().enumerate() {
                    let line = i + 1;
                    while let Some((h, title)) = heads.next_if(|(h, _)| *h <= line) {
                        headings.push((count, title.clone()));
                        placed.push((*h, title.clone()));
                        at.push(*h);
                    }
                    if !kept(line) || !keep(line) {
                        continue;
                    }
                    let set = if unit(line) { &mut own } else { &mut scene };
                    if !set.is_empty() {
                        set.push('\n');
                    }
                    set.push_str(l);
                    at.push(line);
                    count += 1;
                }
                for (h, title) in heads {
                    headings.push((count, title.clone()));
                    placed.push((*h, title.clone()));
                    at.push(*h);
                }
                let key = Key {
                    scene,
                    unit: own,
                    headings,
                };
                Keyed {
                    key,
                    at,
                    headings: placed,
                }
            };
        let mut used: HashSet<Key> = HashSet::new();
        let ctx_keep = |l: usize| unit_of(l).is_none();
        let ctx = self.part(
            doc,
            key_of(&ctx_keep, &|_| false, usize::MAX),
            &mut used,
            cancelled,
            &|l| kept(l) && ctx_keep(l),
            |l| unit_of(l).is_none(),
            0,
        )?;
        let mut parts = Vec::with_capacity(units.len());
        for (k, &(a, _)) in units.iter().enumerate() {
            // The scene above the unit, and the unit.
            let keep = |l: usize| (l < a && unit_of(l).is_none()) || unit_of(l) == Some(k);
            let part = self.part(
                doc,
                key_of(&keep, &|l| unit_of(l) == Some(k), a),
                &mut used,
                cancelled,
                &|l| kept(l) && keep(l),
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
    /// lines `own` says are its own, and about the lines above `start`. `keyed` is its key and
    /// the places of the key's lines in `doc`; `keep` says which lines of `doc` its text keeps.
    /// A cached part checked at other places is moved to these (`shift.rs`).
    #[allow(clippy::too_many_arguments)]
    fn part(
        &mut self,
        doc: &Doc,
        keyed: Keyed,
        used: &mut HashSet<Key>,
        cancelled: &dyn Fn() -> bool,
        keep: &dyn Fn(usize) -> bool,
        own: impl Fn(usize) -> bool,
        start: usize,
    ) -> Option<Part> {
        let Keyed { key, at, headings } = keyed;
        if let Some(p) = self.cache.get(&key) {
            if p.at == at {
                used.insert(key);
                return Some(p.clone());
            }
            if let Some(moved) = moved(p, &LineMap::new(&p.at, &at)) {
                self.last_moved += 1;
                self.cache.insert(key.clone(), moved.clone());
                used.insert(key);
                return Some(moved);
            }
        }
        if cancelled() {
            return None;
        }
        self.last_checked += 1;
        let mut text = String::with_capacity(doc.proof.len());
        for (i, l) in doc.proof.split('\n').enumerate() {
            if i > 0 {
                text.push('\n');
            }
            if keep(i + 1) {
                text.push_str(l);
            }
        }
        let t = guarded(
            start.max(1),
            || check_source_with_sections(&doc.path, &text, &headings),
            &doc.path,
        );
        let mut p = Part {
            context: t.context,
            at,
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

/// A cached part moved by `map`; `None` when a line number in it is not one of the map's.
fn moved(p: &Part, map: &LineMap) -> Option<Part> {
    Some(Part {
        steps: p.steps.iter().map(|t| map.step(t)).collect::<Option<_>>()?,
        syntax: p
            .syntax
            .iter()
            .map(|e| map.syntax(e))
            .collect::<Option<_>>()?,
        warnings: p
            .warnings
            .iter()
            .map(|w| map.warning(w))
            .collect::<Option<_>>()?,
        above: p
            .above
            .iter()
            .map(|w| map.warning(w))
            .collect::<Option<_>>()?,
        context: p
            .context
            .iter()
            .map(|c| map.context(c))
            .collect::<Option<_>>()?,
        at: map.new_lines(),
    })
}
