//! The `quatlab` command line: `check`, `watch`, `show`, `handout`, `exercises`, `reference`.

use clap::{Parser, Subcommand, ValueEnum};
use quatlab::check::exit_code;
use quatlab::driver::check_paths;
use quatlab::render::{json_report, text_report_with, View};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

// Every allocation is counted, so that the memory limit of a statement sees all of it.
#[global_allocator]
static ALLOC: quatlab::budget::CountingAlloc = quatlab::budget::CountingAlloc;

/// The memory and time limits of every statement.
#[derive(clap::Args)]
struct LimitArgs {
    /// The memory one statement may use: bytes, or a number with K, M, G or T (512M, 2G).
    #[arg(long, value_name = "SIZE", default_value = "1G", value_parser = quatlab::budget::parse_size)]
    max_memory: u64,
    /// The time one statement may run, in seconds.
    #[arg(long, value_name = "SECONDS", default_value = "10", value_parser = quatlab::budget::parse_seconds)]
    max_seconds: Duration,
    /// The time one file may take, in seconds: once it has passed, the file's remaining
    /// statements are errors that name the limit.
    #[arg(long, value_name = "SECONDS", default_value = "120", value_parser = quatlab::budget::parse_seconds)]
    max_seconds_per_file: Duration,
}

impl LimitArgs {
    fn apply(&self) {
        quatlab::budget::set_default_limits(quatlab::budget::Limits {
            max_memory: self.max_memory,
            max_time: self.max_seconds,
        });
        quatlab::budget::set_default_file_limit(self.max_seconds_per_file);
    }
}

#[derive(Parser)]
#[command(
    name = "quatlab",
    version,
    about = "Exact verification of 3D rotation mathematics: quaternions, rotation matrices, Euler transforms"
)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Check every step of *.proof files and literate *.md documents (directories are searched).
    Check {
        /// Files or directories: *.proof files, and *.md documents with ```quatlab blocks.
        #[arg(required = true)]
        paths: Vec<PathBuf>,
        /// Output format (json is always the full report: --failures and --quiet are for text).
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
        /// Show only the steps that fail (refuted, erratum-holds, error), with the syntax errors,
        /// warnings and summaries; verified steps and confirmed errata are left out.
        #[arg(long, conflicts_with = "quiet")]
        failures: bool,
        /// Show only the summary, and each unreadable file and syntax error on one line.
        #[arg(short, long)]
        quiet: bool,
        /// Also write a regression test for each step refuted at a witness (refuted, or a
        /// confirmed erratum or mistake): pytest writes test_<stem>_witnesses.py, rust
        /// <stem>_witnesses.rs, one per checked file, in the current directory (or
        /// --emit-tests-dir). The test calls the function under test (the claim's left side) on
        /// the witness and expects the right side's value there. The report is unchanged; one
        /// line on standard error names each file written.
        #[arg(long, value_enum, value_name = "LANG")]
        emit_tests: Option<EmitLang>,
        /// The directory --emit-tests writes into.
        #[arg(long, value_name = "DIR", requires = "emit_tests", default_value = ".")]
        emit_tests_dir: PathBuf,
        #[command(flatten)]
        limits: LimitArgs,
    },
    /// Check files, then check them again whenever they change and print only what changed
    /// (Ctrl-C ends it).
    Watch {
        /// Files or directories: *.proof files, and *.md documents with ```quatlab blocks.
        #[arg(required = true)]
        paths: Vec<PathBuf>,
        /// Re-write this HTML handout after each change (failures marked); the page reloads
        /// itself in the browser when it changes.
        #[arg(long, value_name = "OUT.html")]
        handout: Option<PathBuf>,
        /// The handout's edition.
        #[arg(long, value_enum, default_value_t = EditionArg::Student)]
        edition: EditionArg,
        #[command(flatten)]
        limits: LimitArgs,
    },
    /// Evaluate one expression: exact value, f64 value and rounding error.
    Show {
        /// The expression, in the proof language (declare symbols with --decl).
        expr: String,
        /// Declarations, e.g. "quaternion q" or "angle θ" (repeatable).
        #[arg(long)]
        decl: Vec<String>,
        #[command(flatten)]
        limits: LimitArgs,
    },
    /// Turn checked *.proof files and literate *.md documents into a worked-example handout
    /// (directories are searched).
    Handout {
        /// Files or directories: *.proof files, and *.md documents with ```quatlab blocks.
        #[arg(required = true)]
        paths: Vec<PathBuf>,
        /// Output format.
        #[arg(long, value_enum, default_value_t = DocFormat::Html)]
        format: DocFormat,
        /// The file to write (atomically); standard output if absent.
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// The document title.
        #[arg(long)]
        title: Option<String>,
        /// Leave out the figures.
        #[arg(long)]
        no_figures: bool,
        /// Write the handout even when steps are refuted or fail (they are marked in it);
        /// without it nothing is written and the exit status is 1.
        #[arg(long)]
        allow_failures: bool,
        /// Who the handout is for: students (the derivation, justifications and errata), or
        /// their instructor (also each step's line, f64 evaluation, witness and residual).
        #[arg(long, value_enum, default_value_t = EditionArg::Student)]
        edition: EditionArg,
        #[command(flatten)]
        limits: LimitArgs,
    },
    /// Generate a practice sheet with an exactly checked answer key.
    Exercises {
        /// Topics: hamilton, conjugate-norm, rotate, to-matrix, from-matrix, compose, euler, all.
        #[arg(long, default_value = "all")]
        topic: Vec<String>,
        /// The number of questions.
        #[arg(long, default_value_t = 8)]
        count: usize,
        /// The seed: the same seed gives the same sheet.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Output format.
        #[arg(long, value_enum, default_value_t = DocFormat::Html)]
        format: DocFormat,
        /// The file to write (atomically); standard output if absent.
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
    /// Print the language reference (Markdown; itself a checked proof document).
    Reference,
    /// Serve *.proof files and literate *.md documents to an editor: a Language Server
    /// Protocol server over standard input and output (diagnostics, hover, quick fixes).
    Lsp {
        #[command(flatten)]
        limits: LimitArgs,
    },
}

/// The language reference, `docs/reference.md`.
const REFERENCE: &str = include_str!("../docs/reference.md");

#[derive(Clone, Copy, ValueEnum)]
enum EditionArg {
    Student,
    Instructor,
}

impl From<EditionArg> for quatlab::doc::Edition {
    fn from(e: EditionArg) -> Self {
        match e {
            EditionArg::Student => quatlab::doc::Edition::Student,
            EditionArg::Instructor => quatlab::doc::Edition::Instructor,
        }
    }
}

#[derive(Clone, Copy, ValueEnum)]
enum DocFormat {
    Html,
    Md,
    Tex,
}

impl From<DocFormat> for quatlab::doc::Format {
    fn from(f: DocFormat) -> Self {
        match f {
            DocFormat::Html => quatlab::doc::Format::Html,
            DocFormat::Md => quatlab::doc::Format::Md,
            DocFormat::Tex => quatlab::doc::Format::Tex,
        }
    }
}

#[derive(Clone, Copy, ValueEnum)]
enum EmitLang {
    Pytest,
    Rust,
}

#[derive(Clone, Copy, ValueEnum)]
enum Format {
    Text,
    Json,
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let _ = e.print();
            return ExitCode::from(if e.use_stderr() { 2 } else { 0 });
        }
    };
    match cli.cmd {
        Cmd::Check {
            paths,
            format,
            failures,
            quiet,
            emit_tests,
            emit_tests_dir,
            limits,
        } => {
            let view = match (failures, quiet) {
                (_, true) => View::Quiet,
                (true, false) => View::Failures,
                (false, false) => View::Full,
            };
            if matches!(format, Format::Json) && view != View::Full {
                eprintln!(
                    "error: --failures and --quiet shape the text report; --format json is always the full report"
                );
                return ExitCode::from(2);
            }
            limits.apply();
            let files = check_paths(&paths);
            match format {
                Format::Text => out(&text_report_with(&files, view)),
                Format::Json => out(&format!("{}\n", json_report(&files))),
            }
            if let Some(lang) = emit_tests {
                let target = match lang {
                    EmitLang::Pytest => quatlab::emit::Target::Pytest,
                    EmitLang::Rust => quatlab::emit::Target::Rust,
                };
                match quatlab::cli::run_emit_tests(&files, target, &emit_tests_dir, &paths) {
                    Ok(notes) => notes.iter().for_each(|n| eprintln!("{n}")),
                    Err(e) => {
                        eprintln!("error: {e}");
                        return ExitCode::from(2);
                    }
                }
            }
            ExitCode::from(exit_code(&files) as u8)
        }
        Cmd::Watch {
            paths,
            handout,
            edition,
            limits,
        } => {
            limits.apply();
            let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
            let flag = stop.clone();
            if let Err(e) =
                ctrlc::set_handler(move || flag.store(true, std::sync::atomic::Ordering::SeqCst))
            {
                eprintln!("error: cannot handle Ctrl-C: {e}");
                return ExitCode::from(2);
            }
            let opts = quatlab::doc::Options {
                edition: edition.into(),
                ..Default::default()
            };
            let mut print = |s: &str| {
                use std::io::Write;
                let mut o = std::io::stdout().lock();
                let _ = o.write_all(s.as_bytes());
                let _ = o.flush();
            };
            match quatlab::watch::run(&paths, handout.as_deref(), &opts, stop, &mut print) {
                Ok(()) => {
                    eprintln!("watch: stopped");
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::from(2)
                }
            }
        }
        Cmd::Show { expr, decl, limits } => {
            limits.apply();
            let mut src = String::new();
            for d in &decl {
                src.push_str(d);
                src.push('\n');
            }
            src.push_str("show ");
            src.push_str(&expr);
            src.push('\n');
            let f = quatlab::check::check_source("<command line>", &src);
            out(&quatlab::render::text_file(&f));
            ExitCode::from(exit_code(std::slice::from_ref(&f)) as u8)
        }
        Cmd::Handout {
            paths,
            format,
            output,
            title,
            no_figures,
            allow_failures,
            edition,
            limits,
        } => {
            limits.apply();
            let opts = quatlab::doc::Options {
                title,
                no_figures,
                allow_failures,
                edition: edition.into(),
            };
            finish(quatlab::cli::run_handout(
                &paths,
                format.into(),
                output.as_deref(),
                &opts,
            ))
        }
        Cmd::Exercises {
            topic,
            count,
            seed,
            format,
            output,
        } => finish(quatlab::cli::run_exercises(
            &topic,
            count,
            seed,
            format.into(),
            output.as_deref(),
        )),
        Cmd::Lsp { limits } => {
            limits.apply();
            ExitCode::from(quatlab::lsp::run() as u8)
        }
        Cmd::Reference => {
            use std::io::Write;
            // A closed pipe (`quatlab reference | head`) ends the output with status 2, not a panic.
            match std::io::stdout().lock().write_all(REFERENCE.as_bytes()) {
                Ok(()) => ExitCode::SUCCESS,
                Err(_) => ExitCode::from(2),
            }
        }
    }
}

/// Writes `text` to standard output; a reader that has gone away (`quatlab check … | head`)
/// is not an error worth a panic.
fn out(text: &str) {
    use std::io::Write;
    let _ = std::io::stdout().lock().write_all(text.as_bytes());
}

/// Prints the document (or the note that it was written) and exits 0, or prints the error
/// and exits with its status.
fn finish(result: Result<(String, String), quatlab::cli::CliError>) -> ExitCode {
    match result {
        Ok((stdout, note)) => {
            out(&stdout);
            eprintln!("{note}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.code())
        }
    }
}
