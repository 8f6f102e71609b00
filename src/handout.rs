//! Worked-example handouts: checked proof files turned into a document for students, in HTML
//! (with native MathML), Markdown (with `$…$` math) or LaTeX (a standalone document for
//! `pdflatex`), and the atomic writing shared with the exercise sheets.
//!
//! A [`Handout`] holds the traces of the files in order, the errata the checker found and the
//! figures that belong to the files; the renderers in [`crate::render`] only lay it out.
//!
//! ```
//! use quatlab::check::check_source;
//! use quatlab::handout::{render, Format, Handout, Options};
//!
//! let f = check_source("q.proof", "title: Conjugates\nquaternion p, q\nclaim (p q)* = q* p*\n");
//! let h = Handout::new(vec![f], &Options::default());
//! assert!(render(&h, Format::Html).contains("<math"));
//! ```

use crate::check::{FileTrace, Item, StepTrace, Summary, Verdict};
use crate::render::figures::{self, Figure};
use std::fmt;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The output formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Format {
    /// One self-contained HTML file with MathML and inline SVG.
    Html,
    /// Markdown with `$…$` and `$$…$$` math.
    Md,
    /// A standalone LaTeX document.
    Tex,
}

impl Format {
    /// The usual file extension.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Html => "html",
            Format::Md => "md",
            Format::Tex => "tex",
        }
    }
}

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
}

/// Why a command of the command line did not do its job, with its exit status.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CliError {
    /// The exit status: 1 when the inputs fail their checks, 2 when a command or file is wrong.
    pub code: u8,
    /// What to print on standard error.
    pub message: String,
}

impl CliError {
    /// A usage or input error (exit status 2).
    pub fn usage(message: impl Into<String>) -> CliError {
        CliError {
            code: 2,
            message: message.into(),
        }
    }
}

/// An erratum (or any failed step) listed at the front of the handout.
#[derive(Clone, Debug, PartialEq)]
pub struct ErratumEntry {
    /// The index of the file in [`Handout::files`].
    pub file: usize,
    /// The step.
    pub step: StepTrace,
    /// The step that checks the corrected form across it, if any.
    pub correction: Option<StepTrace>,
}

/// A figure placed after a file.
#[derive(Clone, Debug, PartialEq)]
pub struct Placed {
    /// The index of the file it follows.
    pub file: usize,
    /// The figure.
    pub figure: Figure,
}

/// A handout, ready to render.
#[derive(Clone, Debug, PartialEq)]
pub struct Handout {
    /// The document title.
    pub title: String,
    /// The checked files, in order.
    pub files: Vec<FileTrace>,
    /// Errata and failures, in order.
    pub errata: Vec<ErratumEntry>,
    /// The figures.
    pub figures: Vec<Placed>,
    /// Figures that could not be drawn, with the reason.
    pub figure_errors: Vec<String>,
}

impl Handout {
    /// Builds a handout from checked files.
    pub fn new(files: Vec<FileTrace>, opts: &Options) -> Handout {
        let title = opts.title.clone().unwrap_or_else(|| default_title(&files));
        let mut errata = Vec::new();
        for (i, f) in files.iter().enumerate() {
            for s in f.steps() {
                if s.verdict != Verdict::Verified {
                    let correction = f
                        .steps()
                        .find(|c| c.across.contains(&s.line) && c.verdict == Verdict::Verified)
                        .cloned();
                    errata.push(ErratumEntry {
                        file: i,
                        step: s.clone(),
                        correction,
                    });
                }
            }
        }
        let mut figures = Vec::new();
        let mut figure_errors = Vec::new();
        if !opts.no_figures {
            let mut extraction_done = false;
            let mut paths_done = false;
            for (i, f) in files.iter().enumerate() {
                let uses = |name: &str| file_mentions(f, name);
                if !extraction_done && uses("quat_from_matrix") {
                    extraction_done = true;
                    match figures::extraction_error() {
                        Ok(figure) => figures.push(Placed { file: i, figure }),
                        Err(e) => figure_errors.push(e),
                    }
                }
                if !paths_done && uses("slerp") && uses("R_x") {
                    paths_done = true;
                    match figures::interpolation_paths() {
                        Ok(figure) => figures.push(Placed { file: i, figure }),
                        Err(e) => figure_errors.push(e),
                    }
                }
            }
        }
        Handout {
            title,
            files,
            errata,
            figures,
            figure_errors,
        }
    }

    /// The verdict counts over all files.
    pub fn summary(&self) -> Summary {
        Summary::of(&self.files)
    }

    /// The figures placed after file `i`.
    pub fn figures_after(&self, i: usize) -> impl Iterator<Item = &Figure> {
        self.figures
            .iter()
            .filter(move |p| p.file == i)
            .map(|p| &p.figure)
    }
}

/// Whether any expression of the file contains `name`.
fn file_mentions(f: &FileTrace, name: &str) -> bool {
    f.items.iter().any(|i| match i {
        Item::Claim { expr, .. } => expr.contains(name),
        Item::Step(s) => s.lhs.contains(name) || s.rhs.contains(name),
        Item::Show(s) => s.expr.contains(name),
        Item::Section { .. } => false,
    })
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
pub fn anchor(file: usize, line: usize) -> String {
    format!("f{}-l{line}", file + 1)
}

/// The anchor of a file.
pub fn file_anchor(file: usize) -> String {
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

/// The text with its first letter in upper case.
pub fn capitalise(s: &str) -> String {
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
pub fn sentence(s: &str) -> String {
    let mut out = capitalise(s.trim());
    if !out.ends_with(['.', '!', '?', ':']) {
        out.push('.');
    }
    out
}

/// A short CSS-class-like name of a verdict.
pub fn verdict_class(v: Verdict) -> &'static str {
    match v {
        Verdict::Verified => "ok",
        Verdict::Erratum => "erratum",
        _ => "bad",
    }
}

/// Whether a step's relation is a relation (`=`, `≠`, `~`) rather than the keyword of a
/// statement that failed to evaluate.
pub fn is_relation(s: &StepTrace) -> bool {
    matches!(s.relation.as_str(), "=" | "≠" | "~")
}

/// Renders a handout.
pub fn render(h: &Handout, format: Format) -> String {
    match format {
        Format::Html => crate::render::html::handout(h),
        Format::Md => crate::render::md::handout(h),
        Format::Tex => crate::render::tex::handout(h),
    }
}

/// Why an output could not be written.
#[derive(Debug)]
pub enum WriteError {
    /// The target is a directory.
    IsDirectory(PathBuf),
    /// The target is a proof file (by its extension, or because it is one of the inputs).
    IsProof(PathBuf),
    /// An I/O error, with what was being done.
    Io(String, std::io::Error),
}

impl fmt::Display for WriteError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            WriteError::IsDirectory(p) => write!(
                f,
                "{} is a directory; give a file name with -o",
                p.display()
            ),
            WriteError::IsProof(p) => {
                write!(f, "refusing to overwrite the proof file {}", p.display())
            }
            WriteError::Io(what, e) => write!(f, "{what}: {e}"),
        }
    }
}

impl std::error::Error for WriteError {}

/// Writes `contents` to `path` atomically: into a temporary file in the same directory, which
/// is flushed to disk and then renamed over `path`, so that a failed run leaves either the old
/// file or nothing, never half a file. It refuses to write over a directory, over a `*.proof`
/// file or a literate proof document (a `*.md` file with a `quatlab` block), or over any of
/// `inputs`.
pub fn write_atomic(path: &Path, contents: &str, inputs: &[PathBuf]) -> Result<(), WriteError> {
    if path.is_dir() {
        return Err(WriteError::IsDirectory(path.to_path_buf()));
    }
    if path.extension().is_some_and(|e| e == "proof")
        || (crate::literate::is_markdown_path(path)
            && crate::literate::is_proof_document_file(path))
    {
        return Err(WriteError::IsProof(path.to_path_buf()));
    }
    if let Ok(target) = path.canonicalize() {
        for i in inputs {
            if i.canonicalize().is_ok_and(|c| c == target) {
                return Err(WriteError::IsProof(path.to_path_buf()));
            }
        }
    }
    let name = path.file_name().ok_or_else(|| {
        WriteError::Io(
            format!("cannot write {}", path.display()),
            std::io::Error::other("the path has no file name"),
        )
    })?;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let tmp = dir.join(format!(
        ".{}.tmp-{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    let io = |what: &str| {
        let what = what.to_string();
        move |e| WriteError::Io(what, e)
    };
    let result = (|| {
        let mut f =
            std::fs::File::create(&tmp).map_err(io(&format!("cannot create {}", tmp.display())))?;
        f.write_all(contents.as_bytes())
            .map_err(io(&format!("cannot write {}", tmp.display())))?;
        f.sync_all()
            .map_err(io(&format!("cannot flush {}", tmp.display())))?;
        drop(f);
        std::fs::rename(&tmp, path).map_err(io(&format!(
            "cannot rename {} to {}",
            tmp.display(),
            path.display()
        )))
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// `quatlab handout`: checks `paths`, renders the handout and writes it to `out` (or returns
/// it for standard output when `out` is `None`). Returns the text to print on standard output
/// and a note for standard error.
pub fn run_handout(
    paths: &[PathBuf],
    format: Format,
    out: Option<&Path>,
    opts: &Options,
) -> Result<(String, String), CliError> {
    let files = crate::check::check_paths(paths);
    // The publishing policy: a handout whose steps fail is not handed out by accident.
    if !opts.allow_failures {
        let mut failing: Vec<String> = Vec::new();
        for f in &files {
            if let Some(u) = &f.unreadable {
                failing.push(format!("{}: {u}", f.path));
            }
            for e in &f.syntax_errors {
                failing.push(format!("{}:{}:{}: {}", f.path, e.line, e.column, e.message));
            }
            for st in f.steps() {
                if matches!(
                    st.verdict,
                    Verdict::Refuted | Verdict::ErratumHolds | Verdict::Error
                ) {
                    failing.push(format!(
                        "{}:{}: {} ({}): {}",
                        f.path,
                        st.line,
                        verdict_label(st.verdict).1,
                        st.relation,
                        st.message
                    ));
                }
            }
        }
        if !failing.is_empty() {
            let code = if files
                .iter()
                .any(|f| f.unreadable.is_some() || !f.syntax_errors.is_empty())
            {
                2
            } else {
                1
            };
            return Err(CliError {
                code,
                message: format!(
                    "nothing written: {} step(s) or file(s) fail their checks (use --allow-failures to write the handout with them marked):\n  {}",
                    failing.len(),
                    failing.join("\n  ")
                ),
            });
        }
    }
    let problems: Vec<String> = files
        .iter()
        .filter_map(|f| f.unreadable.as_ref().map(|u| format!("{}: {u}", f.path)))
        .chain(files.iter().flat_map(|f| {
            f.syntax_errors
                .iter()
                .map(|e| e.rendered.trim_end().to_string())
        }))
        .collect();
    let h = Handout::new(files, opts);
    let doc = render(&h, format);
    let s = h.summary();
    let mut note = format!(
        "handout: {} file(s), {} steps verified, {} errata, {} refuted, {} erratum-holds, {} errors",
        h.files.len(),
        s.verified,
        s.erratum,
        s.refuted,
        s.erratum_holds,
        s.error
    );
    for p in &problems {
        note.push_str(&format!("\nwarning: {p}"));
    }
    for e in &h.figure_errors {
        note.push_str(&format!("\nwarning: {e}"));
    }
    match out {
        Some(path) => {
            write_atomic(path, &doc, paths).map_err(|e| CliError::usage(e.to_string()))?;
            note.push_str(&format!("\nwrote {}", path.display()));
            Ok((String::new(), note))
        }
        None => Ok((doc, note)),
    }
}

/// `quatlab exercises`: generates a sheet and writes it to `out` (or returns it for standard
/// output). Returns the text to print on standard output and a note for standard error.
pub fn run_exercises(
    topics: &[String],
    count: usize,
    seed: u64,
    format: Format,
    out: Option<&Path>,
) -> Result<(String, String), String> {
    use crate::exercises::{generate, render as render_sheet, SheetOptions, Topic};
    let topics = Topic::parse_list(topics).map_err(|e| e.to_string())?;
    let sheet = generate(&SheetOptions {
        topics,
        count,
        seed,
    })
    .map_err(|e| e.to_string())?;
    let doc = render_sheet(&sheet, format);
    let claims: usize = sheet.questions.iter().map(|q| q.checked.len()).sum();
    let mut note = format!(
        "exercises: {} questions, seed {seed}, {claims} answer claims verified exactly",
        sheet.questions.len()
    );
    match out {
        Some(path) => {
            write_atomic(path, &doc, &[]).map_err(|e| e.to_string())?;
            note.push_str(&format!("\nwrote {}", path.display()));
            Ok((String::new(), note))
        }
        None => Ok((doc, note)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_directories_and_proofs() {
        let dir = std::env::temp_dir().join(format!("quatlab-atomic-{}", std::process::id()));
        let _ = std::fs::create_dir_all(&dir);
        assert!(matches!(
            write_atomic(&dir, "x", &[]),
            Err(WriteError::IsDirectory(_))
        ));
        assert!(matches!(
            write_atomic(&dir.join("a.proof"), "x", &[]),
            Err(WriteError::IsProof(_))
        ));
        let out = dir.join("out.html");
        assert!(write_atomic(&out, "hello", &[]).is_ok());
        assert_eq!(std::fs::read_to_string(&out).ok().as_deref(), Some("hello"));
        assert!(matches!(
            write_atomic(&out, "x", std::slice::from_ref(&out)),
            Err(WriteError::IsProof(_))
        ));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
