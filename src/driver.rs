//! The driver: the files to check, read from disk and handed to the reader of their kind.
//!
//! [`check_paths`] walks directories for proof files, [`check_path`] reads one file and
//! dispatches it by its [`FileKind`]: a plain proof file goes to [`check_source`], a Markdown
//! file is read by [`crate::literate::parse`] (the proof text and the prose model) and its
//! proof text goes to [`check_source_with_sections`]. The readers know nothing of the checker:
//! the driver is where the two meet, and where what a reader found (the prose math it could
//! not read) becomes the trace's warnings.

use crate::check::{check_source, check_source_with_sections, FileTrace, Warning};
use crate::lang::{render_diagnostic, Diagnostic, SourceMap};
use crate::literate;
use std::path::{Path, PathBuf};

/// The kind of a file to check, by its name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FileKind {
    /// A plain proof file (`*.proof`, or any file that is not Markdown).
    Proof,
    /// A literate Markdown document (`*.md`), whose `quatlab` blocks are the proof.
    Literate,
}

impl FileKind {
    /// The kind of the file at `path`: Markdown by its `.md` extension, else a proof file.
    pub fn of(path: &Path) -> FileKind {
        if literate::is_markdown_path(path) {
            FileKind::Literate
        } else {
            FileKind::Proof
        }
    }
}

/// Checks the text of one file of the given kind, shown as `path` in the trace.
pub fn check_text(path: &str, src: &str, kind: FileKind) -> FileTrace {
    match kind {
        FileKind::Proof => check_source(path, src),
        FileKind::Literate => check_literate(path, src),
    }
}

/// Checks a literate document: its `quatlab` blocks as one proof file, its prose math for
/// syntax errors. The trace's line numbers are the `.md` file's; its title is the document's
/// heading (else a `title:` in a block), its source the `source:` line after the heading
/// (else a `source:` in a block). A Markdown text without a `quatlab` block is reported as
/// not a proof document.
pub fn check_literate(path: &str, src: &str) -> FileTrace {
    let src = src.strip_prefix('\u{feff}').unwrap_or(src);
    let doc = literate::parse(src);
    if doc.proof_blocks == 0 {
        return unreadable(
            path,
            &format!(
                "not a proof document: the file has no ```{} block",
                literate::INFO
            ),
        );
    }
    let mut t = check_source_with_sections(path, &doc.proof, &doc.sections);
    let map = SourceMap::new(src);
    // A syntax error in a block was rendered from the proof text, where the markers of an
    // enclosing block quote or list are blanked; show the `.md` line itself.
    for e in &mut t.syntax_errors {
        e.rendered = with_source_line(&e.rendered, map.line_text(e.line));
    }
    for w in &mut t.warnings {
        w.rendered = with_source_line(&w.rendered, map.line_text(w.line));
    }
    // Prose math is typeset, not checked: what it cannot read is shown as written, with a
    // warning, and the file is not failed for it.
    for d in &doc.errors {
        let lc = map.line_col(d.span.start);
        let shown = Diagnostic::new(
            d.span,
            format!("this math is shown as written: {}", d.message),
        );
        t.warnings.push(Warning {
            line: lc.line,
            column: lc.col,
            message: shown.message.clone(),
            rendered: render_diagnostic(path, src, &shown),
        });
    }
    t.warnings.sort_by_key(|w| (w.line, w.column));
    t.syntax_errors.sort_by_key(|e| (e.line, e.column));
    if let Some(title) = doc.title {
        t.title = Some(title.text);
    }
    if doc.source.is_some() {
        t.source = doc.source;
    }
    t
}

/// Replaces the source line (the second line) of a rendered diagnostic.
fn with_source_line(rendered: &str, line: &str) -> String {
    let mut parts = rendered.splitn(3, '\n');
    match (parts.next(), parts.next(), parts.next()) {
        (Some(head), Some(_), Some(carets)) => format!("{head}\n  {line}\n{carets}"),
        _ => rendered.to_string(),
    }
}

/// Checks a file on disk: a `*.md` file as a literate document (see [`crate::literate`]),
/// any other file as a proof file.
pub fn check_path(path: &Path) -> FileTrace {
    let shown = path.display().to_string();
    match std::fs::read(path) {
        Ok(bytes) => match String::from_utf8(bytes) {
            Ok(src) => check_text(&shown, &src, FileKind::of(path)),
            Err(_) => unreadable(&shown, "the file is not valid UTF-8"),
        },
        Err(e) => unreadable(&shown, &format!("cannot read the file: {e}")),
    }
}

/// The trace of a file that could not be checked at all, saying why.
fn unreadable(path: &str, why: &str) -> FileTrace {
    FileTrace {
        path: path.to_string(),
        title: None,
        source: None,
        syntax_errors: Vec::new(),
        unreadable: Some(why.to_string()),
        items: Vec::new(),
        context: Vec::new(),
        warnings: Vec::new(),
    }
}

/// Checks a whole list of paths: files are checked, directories searched for `*.proof` files
/// (sorted by path). The traces come in that order, the paths in the order given.
///
/// Files are checked in parallel, one whole file per task, on as many threads as the process
/// may use (`RAYON_NUM_THREADS` overrides it); a single file on the main thread is checked on
/// it, without a pool. Every exact value of a file (its contexts are
/// `Rc`s, and constants use a thread-local default context) lives and dies on the thread that
/// checks it; only the finished [`FileTrace`], plain data, crosses threads.
pub fn check_paths(paths: &[PathBuf]) -> Vec<FileTrace> {
    use rayon::prelude::*;
    /// One entry of the report: a file to check, or a directory without proof files.
    enum Job {
        File(PathBuf),
        Empty(String),
    }
    let mut jobs = Vec::new();
    for p in paths {
        if p.is_dir() {
            let mut files = Vec::new();
            collect_proofs(p, &mut files);
            files.sort();
            if files.is_empty() {
                jobs.push(Job::Empty(p.display().to_string()));
            }
            jobs.extend(files.into_iter().map(Job::File));
        } else {
            jobs.push(Job::File(p.clone()));
        }
    }
    let run = |j: &Job| match j {
        Job::File(f) => check_path(f),
        Job::Empty(d) => unreadable(d, "the directory holds no *.proof files"),
    };
    // One file on the program's main thread is checked right there: starting a pool's threads
    // costs more than checking most single files does.
    if jobs.len() == 1 && std::thread::current().name() == Some("main") {
        return jobs.iter().map(run).collect();
    }
    // The workers get the stack of a main thread, since checking recurses as deep as the
    // expressions nest. An indexed parallel iterator collects in the order of `jobs`, whichever
    // thread finishes first. Without a pool the files are checked here, one after another.
    match rayon::ThreadPoolBuilder::new().stack_size(8 << 20).build() {
        Ok(pool) => pool.install(|| jobs.par_iter().map(run).collect()),
        Err(_) => jobs.iter().map(run).collect(),
    }
}

/// Collects the `*.proof` files under `dir`, and the `*.md` files that are proof documents
/// (other Markdown files are skipped).
pub fn collect_proofs(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    for e in rd.flatten() {
        let p = e.path();
        if p.is_dir() {
            collect_proofs(&p, out);
        } else if p.extension().is_some_and(|x| x == "proof")
            || (FileKind::of(&p) == FileKind::Literate && literate::is_proof_document_file(&p))
        {
            out.push(p);
        }
    }
}
