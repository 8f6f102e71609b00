//! The latency of `quatlab lsp` from `didChange` to `publishDiagnostics`, measured as an
//! editor sees it: the built binary over JSON-RPC, after a one-line edit of a step.
//!
//! `cargo bench --bench lsp_latency` (a release build). For each document: open it, wait for
//! its first diagnostics, then edit one step line `ROUNDS` times (each edit a new text, so
//! nothing comes from the cache of an earlier text) and time each change until the
//! diagnostics of its version arrive. Prints the median and the worst. Files may be given as
//! arguments after `--`; the default is the lecture's largest documents and a small file.

#[path = "../tests/lsp/client.rs"]
mod client;

use client::Client;
use std::time::{Duration, Instant};

const ROUNDS: usize = 21;

/// The step lines of a document that an edit can change (a chain step `= …` without a note).
fn step_lines(text: &str) -> Vec<usize> {
    let mut out = Vec::new();
    let md = text.contains("```quatlab");
    let mut in_block = !md;
    for (i, l) in text.lines().enumerate() {
        let t = l.trim_start_matches(['>', ' ']);
        if md && t.starts_with("```") {
            in_block = !in_block && t.starts_with("```quatlab");
            continue;
        }
        if in_block && t.starts_with("= ") && !t.contains('"') && !t.contains('#') {
            out.push(i);
        }
    }
    out
}

/// The text with a comment that names round `k` at the end of line `line`: a one-line edit
/// that changes the claim's text and nothing it says.
fn edited(text: &str, line: usize, k: usize) -> String {
    text.lines()
        .enumerate()
        .map(|(i, l)| {
            if i == line {
                format!("{l}  # edit {k}")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
        + "\n"
}

fn measure(path: &str) -> Option<(Duration, Duration, Duration, usize, usize)> {
    let text = std::fs::read_to_string(path).ok()?;
    let lines = step_lines(&text);
    let line = *lines.get(lines.len() / 2)?;
    let mut c = Client::start(env!("CARGO_BIN_EXE_quatlab"));
    c.initialize(&[]);
    let uri = format!("file:///bench/{}", path.replace('/', "_"));
    let t0 = Instant::now();
    c.open(&uri, 0, &text);
    let _ = c.diagnostics(&uri, 0);
    let open = t0.elapsed();
    let mut times = Vec::new();
    for k in 1..=ROUNDS {
        let new = edited(&text, line, k);
        let t = Instant::now();
        c.change(&uri, k as i64, &new);
        let _ = c.diagnostics(&uri, k as i64);
        times.push(t.elapsed());
    }
    let _ = c.shutdown();
    times.sort();
    Some((
        open,
        times[times.len() / 2],
        *times.last()?,
        line + 1,
        text.lines().count(),
    ))
}

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with("--"))
        .collect();
    let files: Vec<String> = if args.is_empty() {
        [
            "proofs/01-euler-transforms.md",
            "proofs/03-keyframes.md",
            "proofs/08-qpq-rotation.md",
            "proofs/10-quaternion-matrix.md",
            "proofs/05-conjugate.md",
            "tests/data/ok/half-angle-with.proof",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect()
    } else {
        args
    };
    println!(
        "didChange → publishDiagnostics after a one-line edit of a step ({ROUNDS} edits each)"
    );
    println!(
        "{:<40} {:>6} {:>6} {:>10} {:>10} {:>10}",
        "file", "lines", "edit", "open", "median", "worst"
    );
    for f in &files {
        match measure(f) {
            Some((open, med, worst, line, n)) => println!(
                "{:<40} {:>6} {:>6} {:>8.1}ms {:>8.1}ms {:>8.1}ms",
                f,
                n,
                line,
                open.as_secs_f64() * 1e3,
                med.as_secs_f64() * 1e3,
                worst.as_secs_f64() * 1e3
            ),
            None => println!("{f:<40} (no step line to edit, or unreadable)"),
        }
    }
}
