//! The layout pass: checked files (traces, and the prose of literate documents) to the
//! document tree.
//!
//! Each file becomes an article. A proof file's entries are laid out in source order: the
//! statements that set the scene become sentences ("Let q be a quaternion with |q| = 1 for the
//! rest of this section."), each claim a group of steps. A literate document is its prose with
//! the entries of each `quatlab` block in the block's place.

use super::formula::{formula_node, node, Node};
use super::{Block, Detail, Document, Edition, GroupKind, Inline, ListStyle, StepRow, Tone};
use crate::check::{
    elide_long_numbers, fmt_diff, AssumeKind, Context, ContextKind, FileTrace, Hint, Item, Phrase,
    StepTrace, ValueMath,
};
use crate::check::{ShowTrace, Summary, Verdict};
use crate::lang::ast::{Expr, ExprKind, Formula, Rel};
use crate::lang::Span;
use crate::literate::{self, ProofBlock};

mod steps;

/// How a handout is built.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Options {
    /// The document title; by default the file's title, or one made from the files' sources.
    pub title: Option<String>,
    /// Leave the figures out.
    pub no_figures: bool,
    /// Write the handout even when steps fail (they are marked); by default a handout with a
    /// refuted, erratum-holds or error step, or a file that cannot be read or parsed, is not
    /// written.
    pub allow_failures: bool,
    /// Who the handout is for.
    pub edition: Edition,
}

/// An erratum (or any failed step) listed at the front of the handout. A common mistake
/// (a `mistake` step, refuted as it should be) is not one: it is set apart in its place.
#[derive(Clone, Debug, PartialEq)]
pub struct ErratumEntry {
    /// The index of the file in [`Handout::files`].
    pub file: usize,
    /// The step.
    pub step: StepTrace,
    /// The step that checks the corrected form across it, if any.
    pub correction: Option<StepTrace>,
}

/// A handout, ready to lay out.
#[derive(Clone, Debug, PartialEq)]
pub struct Handout {
    /// The document title.
    pub title: String,
    /// The checked files, in order.
    pub files: Vec<FileTrace>,
    /// For each file, its literate document (its prose), if it is one.
    pub documents: Vec<Option<literate::Document>>,
    /// Errata and failures, in order.
    pub errata: Vec<ErratumEntry>,
    /// Whether the files' `figure`s are left out.
    pub no_figures: bool,
    /// Who it is for.
    pub edition: Edition,
}

impl Handout {
    /// Builds a handout from checked proof files (without prose).
    pub fn new(files: Vec<FileTrace>, opts: &Options) -> Handout {
        let n = files.len();
        Handout::with_prose(files, vec![None; n], opts)
    }

    /// Builds a handout from checked files and, for each literate one, its document.
    pub fn with_prose(
        files: Vec<FileTrace>,
        mut documents: Vec<Option<literate::Document>>,
        opts: &Options,
    ) -> Handout {
        documents.resize(files.len(), None);
        let title = opts.title.clone().unwrap_or_else(|| default_title(&files));
        let mut errata = Vec::new();
        for (i, f) in files.iter().enumerate() {
            for s in f
                .steps()
                .filter(|s| s.verdict != Verdict::Verified && !is_mistake(s))
            {
                errata.push(ErratumEntry {
                    file: i,
                    step: s.clone(),
                    correction: correction(f, s).cloned(),
                });
            }
        }
        Handout {
            title,
            files,
            documents,
            errata,
            no_figures: opts.no_figures,
            edition: opts.edition,
        }
    }

    /// The verdict counts over all files.
    pub fn summary(&self) -> Summary {
        Summary::of(&self.files)
    }
}

/// Whether a step is a common mistake shown to students: marked `mistake` and refuted, as it
/// should be (a `mistake` that holds is a failure like any other).
pub fn is_mistake(s: &StepTrace) -> bool {
    s.mistake.is_some() && s.verdict == Verdict::Erratum
}

/// The step of `f` that checks the corrected form across the failed step `s`, if any: the
/// first later step that holds and was checked across it.
fn correction<'a>(f: &'a FileTrace, s: &StepTrace) -> Option<&'a StepTrace> {
    f.steps()
        .find(|c| c.across.contains(&s.line) && c.verdict == Verdict::Verified)
}

/// The title of one file, or for several files one made from the part of their `source:`
/// lines before the first comma when they share it (`Lecture 10: worked examples`).
fn default_title(files: &[FileTrace]) -> String {
    if let [f] = files {
        return f.title.clone().unwrap_or_else(|| f.path.clone());
    }
    let heads: Vec<&str> = files
        .iter()
        .filter_map(|f| f.source.as_deref())
        .map(|s| s.split(',').next().unwrap_or(s).trim())
        .collect();
    match heads.first() {
        Some(h) if !h.is_empty() && heads.iter().all(|x| x == h) && heads.len() == files.len() => {
            format!("{h}: worked examples, checked exactly")
        }
        _ => "Worked examples, checked exactly".to_string(),
    }
}

/// The anchor of a step: `f3-l20` for line 20 of the third file.
pub(crate) fn anchor(file: usize, line: usize) -> String {
    format!("f{}-l{line}", file + 1)
}

/// The anchor of a file.
fn file_anchor(file: usize) -> String {
    format!("f{}", file + 1)
}

/// The mark and words of a verdict, as the handout prints them.
pub fn verdict_label(v: Verdict) -> (&'static str, &'static str) {
    match v {
        Verdict::Verified => ("✓", "verified"),
        Verdict::Refuted => ("✗", "refuted"),
        Verdict::Erratum => ("✗", "erratum: refuted, as the file says"),
        Verdict::ErratumHolds => ("!", "marked erratum, but the step holds"),
        Verdict::Error => ("!", "error"),
    }
}

/// The colour of a verdict.
pub(crate) fn tone(v: Verdict) -> Tone {
    match v {
        Verdict::Verified => Tone::Ok,
        Verdict::Erratum => Tone::Erratum,
        _ => Tone::Bad,
    }
}

/// The text with its first letter in upper case.
pub(crate) fn capitalise(s: &str) -> String {
    // Only an English word is capitalised: a note that starts with a symbol (`q_v × …`,
    // `sin θ …`, `p q`) keeps its notation.
    let first: String = s.chars().take_while(|c| !c.is_whitespace()).collect();
    let word = first.trim_end_matches([',', ':', ';', '.']);
    let plain = word.len() >= 2
        && word.chars().all(|c| c.is_ascii_lowercase())
        && crate::lang::Func::from_name(word).is_none();
    let mut c = s.chars();
    match c.next() {
        Some(f) if plain => f.to_uppercase().chain(c).collect(),
        Some(_) => s.to_string(),
        None => String::new(),
    }
}

/// The text as a sentence: capitalised, and ending with a full stop unless it ends with
/// other punctuation.
pub(crate) fn sentence(s: &str) -> String {
    let mut out = capitalise(s.trim());
    if !out.ends_with(['.', '!', '?', ':']) {
        out.push('.');
    }
    out
}

fn text(s: impl Into<String>) -> Inline {
    Inline::Text(s.into())
}

/// An expression of the file, typeset from its syntax (grouping as written); `src`, its source
/// text, is shown as written only if the trace carries no syntax for it.
fn side(e: &Option<Expr>, src: &str) -> Node {
    match e {
        Some(e) => node(e),
        None => Node::Text(src.to_string()),
    }
}

/// A declared name, as a formula.
fn name_node(name: &str) -> Node {
    node(&Expr::new(ExprKind::Name(name.to_string()), Span::point(0)))
}

/// A verdict's mark in an edition: the student edition says what the step is in plain words
/// (a misprint is "wrong as printed"), the instructor edition in the checker's.
fn mark_in(v: Verdict, edition: Edition) -> Inline {
    let (mark, words) = match (edition, verdict_label(v)) {
        (Edition::Student, (m, _)) => (
            m,
            match v {
                Verdict::Verified => "verified",
                Verdict::Refuted => "wrong",
                Verdict::Erratum => "wrong as printed",
                Verdict::ErratumHolds => "marked as a misprint, but it holds",
                Verdict::Error => "not decided",
            },
        ),
        (Edition::Instructor, label) => label,
    };
    Inline::Mark {
        tone: tone(v),
        mark: mark.into(),
        words: words.into(),
    }
}

/// `n` with the noun that agrees with it: "1 step", "2 steps", "0 steps".
fn count_of(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// Lays out a handout.
pub fn handout(h: &Handout, edition: Edition) -> Document {
    let s = h.summary();
    let failing = s.refuted + s.erratum_holds + s.error;
    // Common mistakes count with the errata in the summary; here they are told apart.
    let mistakes = h
        .files
        .iter()
        .flat_map(|f| f.steps())
        .filter(|s| is_mistake(s))
        .count();
    let confirmed = s.erratum.saturating_sub(mistakes);
    let mut sub = format!(
        "Every step below was checked exactly by quatlab: {}",
        count_of(s.verified, "step", "steps")
    );
    sub.push_str(" verified");
    // A count of none is left out, and one erratum is not "errata".
    match confirmed {
        0 => {}
        1 => sub.push_str(", 1 erratum in the source confirmed"),
        n => sub.push_str(&format!(", {n} errata in the source confirmed")),
    }
    if mistakes > 0 {
        let plural = if mistakes == 1 { "" } else { "s" };
        sub.push_str(&format!(
            ", {mistakes} common mistake{plural} shown to be wrong"
        ));
    }
    if failing > 0 {
        sub.push_str(&format!(", {} failing", count_of(failing, "step", "steps")));
    }
    sub.push('.');
    if edition == Edition::Instructor {
        sub.push_str(" Instructor edition: each step gives its source line, both sides evaluated in f64 and their difference, and for a refuted step the exact witness and residual.");
    }
    let heading = match (&h.documents[..], &h.files[..]) {
        ([Some(d)], [f]) if f.title.as_deref() == Some(h.title.as_str()) => {
            d.title.as_ref().map_or_else(
                || literate::inline_markup(&h.title).0,
                |t| t.content.clone(),
            )
        }
        _ => literate::inline_markup(&h.title).0,
    };
    let mut blocks = Vec::new();
    if h.files.len() > 1 {
        let items = (0..h.files.len())
            .map(|i| {
                vec![Block::Para(vec![Inline::Link {
                    url: format!("#{}", file_anchor(i)),
                    content: file_heading(h, i),
                }])]
            })
            .collect();
        blocks.push(Block::Heading {
            level: 2,
            content: vec![text("Contents")],
        });
        blocks.push(Block::List {
            style: ListStyle::Numbered(1),
            items,
        });
    }
    if !h.errata.is_empty() {
        blocks.push(errata(h));
    }
    for i in 0..h.files.len() {
        blocks.push(article(h, i, edition));
    }
    Document {
        title: literate::inline_markup(&h.title).1,
        heading,
        subtitle: vec![text(sub)],
        blocks,
    }
}

/// A file's heading: a literate document's typeset title, else its title or path.
fn file_heading(h: &Handout, i: usize) -> Vec<Inline> {
    match h.documents.get(i).and_then(|d| d.as_ref()?.title.as_ref()) {
        Some(t) => t.content.clone(),
        None => {
            let f = &h.files[i];
            match &f.title {
                Some(t) => literate::inline_markup(t).0,
                None => vec![text(&f.path)],
            }
        }
    }
}

fn errata(h: &Handout) -> Block {
    let mut items = Vec::new();
    for e in &h.errata {
        // The link names the file by its typeset heading (in a handout of several files).
        // The student edition names no source lines.
        let student = h.edition == Edition::Student;
        let content = match h.files.len() {
            1 if student => vec![text("In the text")],
            1 => vec![text(format!("Line {}", e.step.line))],
            _ => {
                let mut c = file_heading(h, e.file);
                if !student {
                    c.push(text(format!(", line {}", e.step.line)));
                }
                c
            }
        };
        let note = match &e.step.erratum {
            Some(n) => note_sentence(n),
            None => vec![text(sentence(&e.step.message))],
        };
        let mut item = vec![
            Block::Para(vec![Inline::Link {
                url: format!("#{}", anchor(e.file, e.step.line)),
                content,
            }]),
            Block::Para(note),
        ];
        // The step as written and its correction: two rows of one display, each with what it
        // is to its right and its mark at the margin.
        let row = |s: &StepTrace, rel: Rel, what: String, n: usize| {
            Block::Step(StepRow {
                id: format!("errata-{}-{n}", items.len() + 1),
                line: None,
                lhs: Some(side(&s.lhs.expr, &s.lhs)),
                tone: tone(s.verdict),
                formula: Some(Node::Row(vec![Node::Rel(rel), side(&s.rhs.expr, &s.rhs)])),
                code: None,
                verdict: vec![mark_in(s.verdict, h.edition)],
                reason: vec![text(what)],
                notes: Vec::new(),
                diagnostic: None,
                detail: None,
            })
        };
        if let Some(rel) = e.step.relation.rel() {
            item.push(row(&e.step, rel, "As written".into(), 1));
        }
        if let Some(c) = &e.correction {
            let corrected = match h.edition {
                Edition::Student => "Corrected".to_string(),
                Edition::Instructor => format!("Corrected (line {})", c.line),
            };
            match c.relation.rel() {
                Some(rel) => item.push(row(c, rel, corrected, 2)),
                None => item.push(Block::Para(vec![
                    text(format!("{corrected}: ")),
                    mark_in(c.verdict, h.edition),
                ])),
            }
        }
        items.push(item);
    }
    Block::Group {
        kind: GroupKind::Errata,
        id: None,
        blocks: vec![
            Block::Heading {
                level: 2,
                content: vec![text("Errata found in the source")],
            },
            Block::List {
                style: ListStyle::Numbered(1),
                items,
            },
        ],
    }
}

/// One entry of a file in source order: a scene-setting statement or a trace item, with its
/// line.
enum Entry<'a> {
    Context(&'a Context),
    Item(&'a Item),
}

/// The entries of a file in order, each with its line (a section's line is its context's).
fn entries(f: &FileTrace) -> Vec<(usize, Entry<'_>)> {
    let mut out = Vec::new();
    let mut ctx = f.context.iter().peekable();
    for (i, item) in f.items.iter().enumerate() {
        while let Some(c) = ctx.next_if(|c| c.at <= i) {
            if !matches!(c.kind, ContextKind::Section { .. }) {
                out.push((c.line, Entry::Context(c)));
            }
        }
        let line = match item {
            Item::Claim { line, .. } => *line,
            Item::Step(s) => s.line,
            Item::Show(s) => s.line,
            Item::Figure(g) => g.line,
            Item::Section { .. } => f
                .context
                .iter()
                .find(|c| c.at == i && matches!(c.kind, ContextKind::Section { .. }))
                .map_or(0, |c| c.line),
        };
        out.push((line, Entry::Item(item)));
    }
    for c in ctx.filter(|c| !matches!(c.kind, ContextKind::Section { .. })) {
        out.push((c.line, Entry::Context(c)));
    }
    out
}

/// The lines of the section items whose heading the prose already shows: the section a
/// heading starts on its own line, and a `section:` line that is the first statement after a
/// heading and names the same thing (the words of one title, short words aside, are among
/// the other's, as "9. Slerp" and "Slerp"; a `section:` with another title is a subheading
/// and keeps its heading).
fn heading_sections(all: &[(usize, Entry)], headings: &[(usize, String)]) -> Vec<usize> {
    const SHORT: [&str; 12] = [
        "a", "an", "the", "of", "in", "on", "at", "and", "to", "for", "with", "by",
    ];
    let words = |s: &str| -> Vec<String> {
        s.chars()
            .map(|c| if c.is_alphanumeric() { c } else { ' ' })
            .flat_map(char::to_lowercase)
            .collect::<String>()
            .split_whitespace()
            .filter(|w| !SHORT.contains(w) && w.parse::<u64>().is_err() || w.len() > 3)
            // A plural is its singular.
            .map(|w| match w.strip_suffix('s') {
                Some(stem) if stem.chars().count() > 2 => stem.to_string(),
                _ => w.to_string(),
            })
            .collect()
    };
    let within = |a: &[String], b: &[String]| !a.is_empty() && a.iter().all(|w| b.contains(w));
    let mut out = Vec::new();
    let mut prev = 0;
    for (line, e) in all {
        if let Entry::Item(Item::Section { title }) = e {
            let t = words(title);
            let shown = headings.iter().any(|(h, text)| {
                let x = words(text);
                *h == *line || (prev < *h && *h < *line && (within(&t, &x) || within(&x, &t)))
            });
            if shown {
                out.push(*line);
            }
        }
        prev = prev.max(*line);
    }
    out
}

/// A file's path as a handout shows it: never absolute (a reader has no use for the machine's
/// folders). An absolute path is shown relative to the working directory when it lies inside
/// it, and as its file name otherwise; a relative path as it was given.
fn shown_path(path: &str) -> String {
    let p = std::path::Path::new(path);
    if !p.is_absolute() {
        return path.to_string();
    }
    if let Some(rel) = std::env::current_dir()
        .ok()
        .and_then(|cwd| p.strip_prefix(cwd).ok().map(|r| r.display().to_string()))
        .filter(|r| !r.is_empty())
    {
        return rel;
    }
    p.file_name()
        .map_or_else(|| path.to_string(), |n| n.to_string_lossy().into_owned())
}

/// The state of laying out one file.
struct FileLayout<'a> {
    /// The file's trace.
    trace: &'a FileTrace,
    file: usize,
    edition: Edition,
    /// The heading level of a `section:`.
    section_level: u8,
    /// The lines of the file's `section:` lines, for the scope of assumptions.
    section_lines: Vec<usize>,
    /// The lines of the sections that a Markdown heading starts (the heading's own line, or
    /// a `section:` line right after it): the heading is theirs, so they draw none.
    heading_sections: Vec<usize>,
    /// Whether `figure`s are drawn.
    figures: bool,
}

fn article(h: &Handout, i: usize, edition: Edition) -> Block {
    let f = &h.files[i];
    let single = h.files.len() == 1;
    let mut blocks = Vec::new();
    if !single || f.title.as_deref().unwrap_or(&f.path) != h.title {
        blocks.push(Block::Heading {
            level: 2,
            content: file_heading(h, i),
        });
    }
    // The source the author names; the file's path only for the instructor (a student has
    // no use for the name of the file the handout was made from).
    let mut note = Vec::new();
    match (&f.source, edition) {
        (Some(src), Edition::Instructor) => note.push(text(format!("{src} · "))),
        (Some(src), Edition::Student) => note.push(text(src.clone())),
        (None, _) => {}
    }
    if edition == Edition::Instructor {
        note.push(Inline::Code(shown_path(&f.path)));
    }
    if !note.is_empty() {
        blocks.push(Block::Note(note));
    }
    if let Some(u) = &f.unreadable {
        blocks.push(Block::Code {
            text: u.clone(),
            error: true,
        });
    }
    for e in &f.syntax_errors {
        blocks.push(Block::Code {
            text: e.rendered.to_string().trim_end().to_string(),
            error: true,
        });
    }
    let top = if single { 2 } else { 3 };
    let prose = h.documents.get(i).and_then(Option::as_ref);
    let fl = FileLayout {
        trace: f,
        file: i,
        edition,
        // In a literate document a `section:` sits under the prose headings around it (a
        // plain proof file's prose, its comments, has no headings).
        section_level: if prose
            .is_some_and(|d| d.blocks.iter().any(|b| matches!(b, Block::Heading { .. })))
        {
            top + 1
        } else {
            top
        },
        section_lines: f
            .context
            .iter()
            .filter(|c| matches!(c.kind, ContextKind::Section { .. }))
            .map(|c| c.line)
            .collect(),
        heading_sections: Vec::new(),
        figures: !h.no_figures,
    };
    let all = entries(f);
    let fl = FileLayout {
        heading_sections: prose.map_or_else(Vec::new, |d| heading_sections(&all, &d.sections)),
        ..fl
    };
    match prose {
        Some(d) => {
            let mut used = vec![false; all.len()];
            blocks.extend(fl.prose(&d.blocks, d.proof_blocks(), &all, &mut used, top - 2));
            let rest: Vec<&(usize, Entry)> = all
                .iter()
                .zip(&used)
                .filter(|(_, u)| !**u)
                .map(|(e, _)| e)
                .collect();
            blocks.extend(fl.entries(&rest));
        }
        None => blocks.extend(fl.entries(&all.iter().collect::<Vec<_>>())),
    }
    Block::Group {
        kind: GroupKind::Article,
        id: Some(file_anchor(i)),
        blocks,
    }
}

impl FileLayout<'_> {
    /// The prose of a literate document with each proof block's entries in its slot;
    /// headings move down by `shift` levels.
    fn prose(
        &self,
        blocks: &[Block],
        proofs: &[ProofBlock],
        all: &[(usize, Entry)],
        used: &mut [bool],
        shift: u8,
    ) -> Vec<Block> {
        let mut out = Vec::new();
        for b in blocks {
            match b {
                Block::Heading { level, content } => out.push(Block::Heading {
                    level: level.saturating_add(shift).clamp(2, 6),
                    content: content.clone(),
                }),
                Block::List { style, items } => out.push(Block::List {
                    style: *style,
                    items: items
                        .iter()
                        .map(|it| self.prose(it, proofs, all, used, shift))
                        .collect(),
                }),
                Block::Quote(blocks) => {
                    out.push(Block::Quote(self.prose(blocks, proofs, all, used, shift)))
                }
                Block::ProofSlot(n) => {
                    if let Some(pb) = proofs.get(*n) {
                        out.extend(self.proof_block(pb, all, used));
                    }
                }
                other => out.push(other.clone()),
            }
        }
        out
    }

    fn proof_block(
        &self,
        pb: &ProofBlock,
        all: &[(usize, Entry)],
        used: &mut [bool],
    ) -> Vec<Block> {
        let mut mine = Vec::new();
        for (k, e) in all.iter().enumerate() {
            if !used[k] && pb.contains_line(e.0) {
                used[k] = true;
                mine.push(e);
            }
        }
        self.entries(&mine)
    }

    /// Lays out entries in order: context sentences, claims with their steps, values.
    fn entries(&self, entries: &[&(usize, Entry)]) -> Vec<Block> {
        let mut out = Vec::new();
        let mut claim: Option<Vec<Block>> = None;
        // The claim's statement, shown by itself only when no step follows it.
        let mut claim_head: Vec<Inline> = Vec::new();
        let mut scene: Vec<Inline> = Vec::new();
        let close =
            |out: &mut Vec<Block>, claim: &mut Option<Vec<Block>>, head: &mut Vec<Inline>| {
                let head = std::mem::take(head);
                if let Some(mut blocks) = claim.take() {
                    let stepped = blocks.iter().any(|b| {
                        matches!(
                            b,
                            Block::Step(_)
                                | Block::Group {
                                    kind: GroupKind::Mistake,
                                    ..
                                }
                        )
                    });
                    if !stepped && !head.is_empty() {
                        blocks.insert(0, Block::Para(head));
                    }
                    out.push(Block::Group {
                        kind: GroupKind::Claim,
                        id: None,
                        blocks,
                    });
                }
            };
        let flush = |out: &mut Vec<Block>, scene: &mut Vec<Inline>| {
            if !scene.is_empty() {
                out.push(Block::Group {
                    kind: GroupKind::Context,
                    id: None,
                    blocks: vec![Block::Para(std::mem::take(scene))],
                });
            }
        };
        let mut taken: Vec<usize> = Vec::new();
        let mut k = 0;
        while k < entries.len() {
            let (line, e) = entries[k];
            k += 1;
            match e {
                Entry::Context(c) => {
                    if let (
                        ContextKind::With {
                            substitutions,
                            formulas,
                        },
                        Some(blocks),
                    ) = (&c.kind, claim.as_mut())
                    {
                        blocks.push(Block::Note(with_sentence(substitutions, formulas)));
                        continue;
                    }
                    close(&mut out, &mut claim, &mut claim_head);
                    if taken.contains(&(k - 1)) {
                        continue;
                    }
                    // A declaration takes the unit constraints on its names among the
                    // statements that follow it before the next step.
                    let mut units = Vec::new();
                    if let ContextKind::Declare { names, .. } = &c.kind {
                        for (j, (_, e)) in entries.iter().enumerate().skip(k) {
                            let Entry::Context(n) = e else { break };
                            if let ContextKind::Assume {
                                condition,
                                what: AssumeKind::Unit,
                                formula,
                            } = &n.kind
                            {
                                if names.iter().any(|x| unit_of(condition) == Some(x)) {
                                    units.push((formula, condition.as_str()));
                                    taken.push(j);
                                }
                            }
                        }
                    }
                    if !scene.is_empty() {
                        scene.push(text(" "));
                    }
                    scene.extend(self.context_sentence(c, &units));
                }
                Entry::Item(item) => {
                    flush(&mut out, &mut scene);
                    match item {
                        Item::Section { .. } if self.heading_sections.contains(line) => {
                            close(&mut out, &mut claim, &mut claim_head);
                        }
                        Item::Section { title } => {
                            close(&mut out, &mut claim, &mut claim_head);
                            out.push(Block::Heading {
                                level: self.section_level,
                                content: literate::inline_markup(title).0,
                            });
                        }
                        Item::Claim { expr, parsed, .. } => {
                            close(&mut out, &mut claim, &mut claim_head);
                            let mut head = Vec::new();
                            if self.edition == Edition::Instructor {
                                head.push(Inline::Num(format!("{line}")));
                                head.push(text(" "));
                            }
                            head.push(Inline::Strong(vec![text("Claim:")]));
                            head.push(text(" "));
                            head.push(Inline::Math(side(parsed, expr)));
                            claim_head = head;
                            claim = Some(Vec::new());
                        }
                        Item::Step(s) => {
                            let last = match claim.as_ref() {
                                Some(blocks) => blocks.last(),
                                None => out.last(),
                            };
                            let continues = matches!(last, Some(Block::Step(_)));
                            let b = if is_mistake(s) {
                                self.mistake(s)
                            } else {
                                let mut st = self.step(s);
                                if !continues {
                                    st.lhs = Some(side(&s.lhs.expr, &s.lhs));
                                }
                                Block::Step(st)
                            };
                            match claim.as_mut() {
                                Some(blocks) => blocks.push(b),
                                None => out.push(b),
                            }
                        }
                        Item::Show(s) => {
                            close(&mut out, &mut claim, &mut claim_head);
                            out.push(self.show(s));
                        }
                        Item::Figure(g) => {
                            close(&mut out, &mut claim, &mut claim_head);
                            if self.figures {
                                out.push(Block::Figure {
                                    id: format!("{}-figure-{}", file_anchor(self.file), g.line),
                                    figure: g.clone(),
                                });
                            }
                        }
                    }
                }
            }
        }
        flush(&mut out, &mut scene);
        close(&mut out, &mut claim, &mut claim_head);
        out
    }

    /// Where an assumption on `line` stops holding, in words.
    fn scope(&self, line: usize) -> &'static str {
        if self.section_lines.iter().any(|l| *l < line) {
            " for the rest of this section"
        } else if self.section_lines.iter().any(|l| *l > line) {
            " until the first section"
        } else {
            " from here on"
        }
    }
}

/// The symbol `x` of a unit constraint `|x| = 1` (or `‖x‖ = 1`, `|x|² = 1`).
fn unit_of(condition: &str) -> Option<&str> {
    let c = condition.trim();
    let inner = c
        .strip_prefix('|')
        .and_then(|r| r.split_once('|'))
        .or_else(|| c.strip_prefix('‖').and_then(|r| r.split_once('‖')))?;
    Some(inner.0.trim())
}

fn with_sentence(substitutions: &[String], formulas: &[Formula]) -> Vec<Inline> {
    let mut out = vec![text("Substituting ")];
    for (n, s) in substitutions.iter().enumerate() {
        if n > 0 {
            out.push(text(if n + 1 == substitutions.len() {
                " and "
            } else {
                ", "
            }));
        }
        out.push(Inline::Math(match formulas.get(n) {
            Some(f) => formula_node(f),
            None => Node::Text(s.clone()),
        }));
    }
    out.push(text(" for the rest of this chain:"));
    out
}

fn note_inlines(note: &str) -> Vec<Inline> {
    literate::note_inlines(note).0
}

/// A note as a sentence (see [`sentence`]), its `$…$` typeset.
fn note_sentence(note: &str) -> Vec<Inline> {
    let mut out = note_inlines(note.trim());
    if let Some(Inline::Text(t)) = out.first_mut() {
        *t = capitalise(t);
    }
    match out.last_mut() {
        Some(Inline::Text(t)) if t.trim_end().ends_with(['.', '!', '?', ':']) => {}
        Some(Inline::Text(t)) => t.push('.'),
        Some(_) => out.push(text(".")),
        None => {}
    }
    out
}
