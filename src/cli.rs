//! The command line's `handout` and `exercises`: checking the inputs, the publishing policy,
//! and atomic writing (never over a directory or a proof file).

use crate::check::Verdict;
use crate::doc::Format;
use crate::handout::{
    check_documents, render, render_md_with_files, render_sheet, verdict_label, Handout, Options,
};
use std::fmt;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Why a command of the command line did not do its job. Its [`Display`](fmt::Display) is
/// what to print on standard error, [`CliError::code`] the exit status.
#[derive(Debug)]
pub enum CliError {
    /// Steps or files fail their checks and `--allow-failures` was not given: nothing was
    /// written.
    Failing {
        /// Each failure, `FILE:LINE: …`, in the order of the files.
        failures: Vec<String>,
        /// Whether a file is unreadable or has syntax errors (exit status 2, else 1).
        unusable_input: bool,
    },
    /// The output could not be written.
    Write(WriteError),
    /// The exercise sheet could not be made (an unknown topic, a bad count, a failed check).
    Exercises(crate::exercises::ExerciseError),
}

impl CliError {
    /// The exit status: 1 when the steps of the inputs fail their checks, 2 when a command,
    /// an option or a file is wrong.
    pub fn code(&self) -> u8 {
        match self {
            CliError::Failing {
                unusable_input: false,
                ..
            } => 1,
            CliError::Failing { .. } | CliError::Write(_) | CliError::Exercises(_) => 2,
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Failing { failures, .. } => write!(
                f,
                "nothing written: {} step(s) or file(s) fail their checks (use --allow-failures to write the handout with them marked):\n  {}",
                failures.len(),
                failures.join("\n  ")
            ),
            CliError::Write(e) => write!(f, "{e}"),
            CliError::Exercises(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for CliError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            CliError::Failing { .. } => None,
            CliError::Write(e) => Some(e),
            CliError::Exercises(e) => Some(e),
        }
    }
}

impl From<WriteError> for CliError {
    fn from(e: WriteError) -> Self {
        CliError::Write(e)
    }
}

impl From<crate::exercises::ExerciseError> for CliError {
    fn from(e: crate::exercises::ExerciseError) -> Self {
        CliError::Exercises(e)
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

impl std::error::Error for WriteError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            WriteError::Io(_, e) => Some(e),
            WriteError::IsDirectory(_) | WriteError::IsProof(_) => None,
        }
    }
}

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
    let (files, documents) = check_documents(paths);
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
            let unusable_input = files
                .iter()
                .any(|f| f.unreadable.is_some() || !f.syntax_errors.is_empty());
            return Err(CliError::Failing {
                failures: failing,
                unusable_input,
            });
        }
    }
    let problems: Vec<String> = files
        .iter()
        .filter_map(|f| f.unreadable.as_ref().map(|u| format!("{}: {u}", f.path)))
        .chain(files.iter().flat_map(|f| {
            f.syntax_errors
                .iter()
                .map(|e| e.rendered.to_string().trim_end().to_string())
        }))
        .collect();
    let h = Handout::with_prose(files, documents, opts);
    // Markdown written to a file keeps its figures in SVG files beside it.
    let (doc, figure_files) = match (format, out) {
        (Format::Md, Some(path)) => {
            let prefix = path
                .file_stem()
                .map_or("handout".to_string(), |s| s.to_string_lossy().into_owned());
            render_md_with_files(&h, &prefix)
        }
        _ => (render(&h, format), Vec::new()),
    };
    let s = h.summary();
    let mut note = format!(
        "handout ({} edition): {} file(s), {} steps verified, {} errata, {} refuted, {} erratum-holds, {} errors",
        h.edition.name(),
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
    match out {
        Some(path) => {
            let dir = path.parent().unwrap_or(Path::new(""));
            for (name, svg) in &figure_files {
                let file = dir.join(name);
                write_atomic(&file, svg, paths)?;
                note.push_str(&format!("\nwrote {}", file.display()));
            }
            write_atomic(path, &doc, paths)?;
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
) -> Result<(String, String), CliError> {
    use crate::exercises::{generate, SheetOptions, Topic};
    let topics = Topic::parse_list(topics)?;
    let sheet = generate(&SheetOptions {
        topics,
        count,
        seed,
    })?;
    let doc = render_sheet(&sheet, format);
    let claims: usize = sheet.questions.iter().map(|q| q.checked.len()).sum();
    let mut note = format!(
        "exercises: {} questions, seed {seed}, {claims} answer claims verified exactly",
        sheet.questions.len()
    );
    match out {
        Some(path) => {
            write_atomic(path, &doc, &[])?;
            note.push_str(&format!("\nwrote {}", path.display()));
            Ok((String::new(), note))
        }
        None => Ok((doc, note)),
    }
}

/// `quatlab check --emit-tests`: writes, for each checked file with a step refuted at a
/// witness, its regression tests into `dir` ([`crate::emit::Target::file_name`]). Returns one
/// line for standard error per file: what was written, or why nothing was.
pub fn run_emit_tests(
    files: &[crate::check::FileTrace],
    target: crate::emit::Target,
    dir: &Path,
    inputs: &[PathBuf],
) -> Result<Vec<String>, WriteError> {
    use crate::emit::{cases, pytest, rust, Target};
    let mut notes = Vec::new();
    let mut written: Vec<PathBuf> = Vec::new();
    for f in files {
        let (cs, skipped) = cases(f);
        if cs.is_empty() {
            if !skipped.is_empty() {
                notes.push(format!(
                    "{}: no regression test written: {}",
                    f.path,
                    skipped
                        .iter()
                        .map(|k| format!("line {}: {}", k.line, k.why))
                        .collect::<Vec<_>>()
                        .join("; ")
                ));
            }
            continue;
        }
        let path = dir.join(target.file_name(&f.path));
        if written.contains(&path) {
            return Err(WriteError::Io(
                format!("cannot write {}", path.display()),
                std::io::Error::other(
                    "two checked files have the same name; emit them one at a time",
                ),
            ));
        }
        let text = match target {
            Target::Pytest => pytest(&f.path, &cs, &skipped),
            Target::Rust => rust(&f.path, &cs, &skipped),
        };
        write_atomic(&path, &text, inputs)?;
        let lines: Vec<String> = cs.iter().map(|c| c.line.to_string()).collect();
        notes.push(format!(
            "wrote {}: {} regression test(s), from line(s) {} of {}",
            path.display(),
            cs.len(),
            lines.join(", "),
            f.path
        ));
        written.push(path);
    }
    Ok(notes)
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
