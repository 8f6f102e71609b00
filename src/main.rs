//! The `quatlab` command line: `check`, `show`.

use clap::{Parser, Subcommand, ValueEnum};
use quatlab::check::{check_paths, exit_code};
use quatlab::render::{json_report, text_report};
use std::path::PathBuf;
use std::process::ExitCode;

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
    /// Check every step of *.proof files (directories are searched).
    Check {
        /// Files or directories.
        #[arg(required = true)]
        paths: Vec<PathBuf>,
        /// Output format.
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
    },
    /// Evaluate one expression: exact value, f64 value and rounding error.
    Show {
        /// The expression, in the proof language (declare symbols with --decl).
        expr: String,
        /// Declarations, e.g. "quaternion q" or "angle θ" (repeatable).
        #[arg(long)]
        decl: Vec<String>,
    },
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
        Cmd::Check { paths, format } => {
            let files = check_paths(&paths);
            match format {
                Format::Text => print!("{}", text_report(&files)),
                Format::Json => println!("{}", json_report(&files)),
            }
            ExitCode::from(exit_code(&files) as u8)
        }
        Cmd::Show { expr, decl } => {
            let mut src = String::new();
            for d in &decl {
                src.push_str(d);
                src.push('\n');
            }
            src.push_str("show ");
            src.push_str(&expr);
            src.push('\n');
            let f = quatlab::check::check_source("<command line>", &src);
            print!("{}", quatlab::render::text_file(&f));
            ExitCode::from(exit_code(std::slice::from_ref(&f)) as u8)
        }
    }
}
