//! The latency of `quatlab lsp` from `didChange` to `publishDiagnostics`, measured as an
//! editor sees it: the built binary over JSON-RPC, after a one-line edit of a step.
//!
//! `cargo bench --bench lsp_latency` (a release build). For each document: open it, wait for
//! its first diagnostics, then edit one step line `ROUNDS` times (each edit a new text, so
//! nothing comes from the cache of an earlier text) and time each change until the
//! diagnostics of its version arrive; then insert lines above that step `ROUNDS` times (1, 2 or
//! 3 comment lines, a different number each round, so every statement below sits at other
//! lines than in the text before), timed the same way. Prints the median and the worst of
//! each. Files may be given as arguments after `--`; the default is the lecture's largest
//! documents and a small file.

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

/// `lines` with `n` comment lines naming round `k` inserted before line `line`.
fn inserted(lines: &[&str], line: usize, k: usize, n: usize) -> String {
    let mut out: Vec<String> = lines[..line].iter().map(|l| l.to_string()).collect();
    out.extend((0..n).map(|j| format!("# note {k}.{j}")));
    out.extend(lines[line..].iter().map(|l| l.to_string()));
    out.join("\n") + "\n"
}

/// The median and the worst time from each change to its diagnostics; the versions start at
/// `first`.
fn timed(c: &mut Client, uri: &str, texts: &[String], first: usize) -> (Duration, Duration) {
    let mut times = Vec::new();
    for (k, new) in texts.iter().enumerate() {
        let v = (first + k) as i64;
        let t = Instant::now();
        c.change(uri, v, new);
        let _ = c.diagnostics(uri, v);
        times.push(t.elapsed());
    }
    times.sort();
    (times[times.len() / 2], times[times.len() - 1])
}

/// What one document measured.
struct Measured {
    open: Duration,
    edit: (Duration, Duration),
    insert: (Duration, Duration),
    line: usize,
    lines: usize,
}

fn measure(path: &str) -> Option<Measured> {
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
    let edits: Vec<String> = (1..=ROUNDS).map(|k| edited(&text, line, k)).collect();
    let edit = timed(&mut c, &uri, &edits, 1);
    // The step keeps the last edit's text: only the lines' places change.
    let last: Vec<&str> = edits.last()?.lines().collect();
    let inserts: Vec<String> = (1..=ROUNDS)
        .map(|k| inserted(&last, line, k, k % 3 + 1))
        .collect();
    let insert = timed(&mut c, &uri, &inserts, ROUNDS + 1);
    let _ = c.shutdown();
    Some(Measured {
        open,
        edit,
        insert,
        line: line + 1,
        lines: text.lines().count(),
    })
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
        "didChange → publishDiagnostics ({ROUNDS} changes each): a one-line edit of a step, and lines inserted above it"
    );
    println!(
        "{:<40} {:>6} {:>6} {:>10} {:>10} {:>10} {:>10} {:>10}",
        "file", "lines", "edit", "open", "edit med", "worst", "ins med", "worst"
    );
    let ms = |d: Duration| format!("{:>8.1}ms", d.as_secs_f64() * 1e3);
    for f in &files {
        match measure(f) {
            Some(m) => println!(
                "{:<40} {:>6} {:>6} {} {} {} {} {}",
                f,
                m.lines,
                m.line,
                ms(m.open),
                ms(m.edit.0),
                ms(m.edit.1),
                ms(m.insert.0),
                ms(m.insert.1)
            ),
            None => println!("{f:<40} (no step line to edit, or unreadable)"),
        }
    }
}
