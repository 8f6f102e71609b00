//! `quatlab watch`: the files checked again whenever they change, and only what changed printed.
//!
//! A [`Watch`] holds the last trace of every watched file. [`Watch::round`] reads the files
//! again (a directory is searched as `quatlab check DIR` does) and checks those whose contents
//! differ from the last round; [`changes`] compares two traces of a file step by step. The loop
//! in [`run`] waits for the file system (`notify`, on the directories, so that the rename of an
//! editor's atomic save is seen like a write), lets a burst of events settle for
//! [`DEBOUNCE`], and runs a round; with a handout it re-writes the handout after each round
//! in which a file changed, with a small script that reloads the page in the browser.
//!
//! The change lines, one per step, then one summary line per changed file:
//!
//! ```text
//! notes.md:14: now verified (was refuted): q q* = |q|²
//! notes.md:20: now refuted (was verified): cos(2θ) = 2cos θ — the two sides differ at the witness point
//! notes.md:20:   witness: θ = -126.87°…, with cos θ = -3/5
//! notes.md:22: new, verified: p* q* = (q p)*
//! notes.md:18: removed (was verified): R_z(θ)[2, 1] = sin θ
//! notes.md: 4 steps changed — line 14 now verified, line 20 now refuted, line 22 new, line 18 removed; 84 verified, 1 refuted
//! ```

use crate::check::{FileTrace, StepTrace, Summary, Verdict};
use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{mpsc, Arc};
use std::time::Duration;

/// How long a burst of file-system events must be quiet before the files are checked again:
/// an editor's save is several events (a write, a rename, a change of attributes).
pub const DEBOUNCE: Duration = Duration::from_millis(100);

/// How often the reloading page asks whether the handout has changed, in milliseconds.
const RELOAD_POLL_MS: u32 = 500;

/// One change of a file's steps between two rounds.
#[derive(Clone, Debug, PartialEq)]
pub enum Change {
    /// A step whose verdict or message changed.
    Changed {
        /// The step's line now.
        line: usize,
        /// The step's text, `LHS REL RHS`.
        text: String,
        /// The verdict before.
        was: Verdict,
        /// The verdict now.
        now: Verdict,
        /// The message now.
        message: String,
        /// The witness now, as the report writes it.
        witness: Option<String>,
    },
    /// A step that was not there.
    New {
        /// Its line.
        line: usize,
        /// Its text.
        text: String,
        /// Its verdict.
        now: Verdict,
        /// Its message.
        message: String,
        /// Its witness.
        witness: Option<String>,
    },
    /// A step that is gone.
    Removed {
        /// Its line before.
        line: usize,
        /// Its text.
        text: String,
        /// Its verdict before.
        was: Verdict,
    },
}

impl Change {
    fn line(&self) -> usize {
        match self {
            Change::Changed { line, .. }
            | Change::New { line, .. }
            | Change::Removed { line, .. } => *line,
        }
    }
}

fn step_text(s: &StepTrace) -> String {
    match s.relation {
        crate::check::Relation::Rel(r) => format!("{} {} {}", s.lhs, r.as_str(), s.rhs),
        crate::check::Relation::Failed(st) => {
            let t = if s.lhs.is_empty() { &s.rhs } else { &s.lhs };
            format!("{} {t}", st.keyword()).trim().to_string()
        }
    }
}

fn witness_text(s: &StepTrace) -> Option<String> {
    let w = s.witness.as_ref()?;
    let mut parts: Vec<String> = w.point.iter().map(|(k, v)| format!("{k} = {v}")).collect();
    for (k, v) in &w.angles {
        parts.push(format!("{k} = {v}"));
    }
    Some(format!(
        "{}; lhs = {}, rhs = {}",
        if parts.is_empty() {
            "no symbols".to_string()
        } else {
            parts.join(", ")
        },
        w.lhs,
        w.rhs
    ))
}

/// The changes of a file's steps from `old` to `new`. Steps are matched by their text (the
/// `k`-th step with a text to the `k`-th with the same text), so a line inserted above a step
/// moves it without changing it; a matched step whose verdict or message differs is
/// [`Change::Changed`], an unmatched one new or removed. In the order of the lines, removed
/// steps after the others.
pub fn changes(old: &FileTrace, new: &FileTrace) -> Vec<Change> {
    let mut olds: Vec<(String, &StepTrace, bool)> =
        old.steps().map(|s| (step_text(s), s, false)).collect();
    let mut out = Vec::new();
    for s in new.steps() {
        let text = step_text(s);
        match olds.iter_mut().find(|(t, _, used)| !*used && *t == text) {
            Some(o) => {
                o.2 = true;
                if o.1.verdict != s.verdict || o.1.message != s.message {
                    out.push(Change::Changed {
                        line: s.line,
                        text,
                        was: o.1.verdict,
                        now: s.verdict,
                        message: s.message.to_string(),
                        witness: witness_text(s),
                    });
                }
            }
            None => out.push(Change::New {
                line: s.line,
                text,
                now: s.verdict,
                message: s.message.to_string(),
                witness: witness_text(s),
            }),
        }
    }
    out.sort_by_key(Change::line);
    for (text, s, used) in olds {
        if !used {
            out.push(Change::Removed {
                line: s.line,
                text,
                was: s.verdict,
            });
        }
    }
    out
}

/// The counts of a trace, `84 verified, 1 refuted` (only the verdicts that occur; syntax errors
/// and warnings after them).
pub fn counts(f: &FileTrace) -> String {
    let s = Summary::of(std::slice::from_ref(f));
    let mut parts: Vec<String> = [
        (s.verified, "verified"),
        (s.refuted, "refuted"),
        (s.erratum, "erratum"),
        (s.erratum_holds, "erratum-holds"),
        (s.error, "error"),
    ]
    .iter()
    .filter(|(n, _)| *n > 0)
    .map(|(n, name)| format!("{n} {name}"))
    .collect();
    if !f.syntax_errors.is_empty() {
        parts.push(format!("{} syntax error(s)", f.syntax_errors.len()));
    }
    if parts.is_empty() {
        parts.push("no steps".to_string());
    }
    parts.join(", ")
}

/// The lines that report the changes of a file from `old` to `new` (ending in a newline), or
/// nothing when the report would be the same.
fn report_changes(old: &FileTrace, new: &FileTrace) -> String {
    let path = &new.path;
    let mut out = String::new();
    let cs = changes(old, new);
    let mut summary = Vec::new();
    for c in &cs {
        match c {
            Change::Changed {
                line,
                text,
                was,
                now,
                message,
                witness,
            } => {
                let _ = write!(
                    out,
                    "{path}:{line}: now {} (was {}): {text}",
                    now.as_str(),
                    was.as_str()
                );
                if now.is_failure() && !message.is_empty() {
                    let _ = write!(out, " — {message}");
                }
                out.push('\n');
                if let (true, Some(w)) = (*now == Verdict::Refuted, witness) {
                    let _ = writeln!(out, "{path}:{line}:   witness: {w}");
                }
                summary.push(format!("line {line} now {}", now.as_str()));
            }
            Change::New {
                line,
                text,
                now,
                message,
                witness,
            } => {
                let _ = write!(out, "{path}:{line}: new, {}: {text}", now.as_str());
                if now.is_failure() && !message.is_empty() {
                    let _ = write!(out, " — {message}");
                }
                out.push('\n');
                if let (true, Some(w)) = (*now == Verdict::Refuted, witness) {
                    let _ = writeln!(out, "{path}:{line}:   witness: {w}");
                }
                summary.push(format!("line {line} new ({})", now.as_str()));
            }
            Change::Removed { line, text, was } => {
                let _ = writeln!(out, "{path}:{line}: removed (was {}): {text}", was.as_str());
                summary.push(format!("line {line} removed"));
            }
        }
    }
    // Syntax errors are reported whole when they change.
    let old_errors: Vec<&crate::lang::SourceDiagnostic> =
        old.syntax_errors.iter().map(|e| &e.rendered).collect();
    let mut syntax_changed = false;
    for e in &new.syntax_errors {
        if !old_errors.contains(&&e.rendered) {
            let _ = writeln!(out, "syntax error:\n{}", e.rendered.to_string().trim_end());
            syntax_changed = true;
        }
    }
    let fixed = old
        .syntax_errors
        .iter()
        .filter(|e| !new.syntax_errors.iter().any(|n| n.rendered == e.rendered))
        .count();
    if fixed > 0 {
        let _ = writeln!(out, "{path}: {fixed} syntax error(s) gone");
        syntax_changed = true;
    }
    if cs.is_empty() && !syntax_changed {
        return String::new();
    }
    let head = match cs.len() {
        0 => "no step changed".to_string(),
        1 => "1 step changed".to_string(),
        n => format!("{n} steps changed"),
    };
    let _ = writeln!(
        out,
        "{path}: {head}{}; {}",
        if summary.is_empty() {
            String::new()
        } else {
            format!(" — {}", summary.join(", "))
        },
        counts(new)
    );
    out
}

/// The watched files and what was last seen of each.
pub struct Watch {
    paths: Vec<PathBuf>,
    /// Per file: its contents (`None` when unreadable) and its last trace.
    seen: HashMap<PathBuf, (Option<Vec<u8>>, FileTrace)>,
    /// The files, in report order.
    order: Vec<PathBuf>,
}

/// The files `paths` name, as `quatlab check` finds them: files as given, directories searched
/// for `*.proof` files and proof documents, sorted.
fn list_files(paths: &[PathBuf]) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for p in paths {
        if p.is_dir() {
            let mut files = Vec::new();
            crate::driver::collect_proofs(p, &mut files);
            files.sort();
            out.extend(files);
        } else {
            out.push(p.clone());
        }
    }
    out
}

impl Watch {
    /// Checks every file of `paths` once: the watch and the full report.
    pub fn start(paths: &[PathBuf]) -> (Watch, Vec<FileTrace>) {
        let files = crate::driver::check_paths(paths);
        let order = list_files(paths);
        let mut seen = HashMap::new();
        for p in &order {
            if let Some(t) = files.iter().find(|f| f.path == p.display().to_string()) {
                seen.insert(p.clone(), (std::fs::read(p).ok(), t.clone()));
            }
        }
        (
            Watch {
                paths: paths.to_vec(),
                seen,
                order,
            },
            files,
        )
    }

    /// The traces of the watched files, in report order.
    pub fn traces(&self) -> Vec<FileTrace> {
        self.order
            .iter()
            .filter_map(|p| self.seen.get(p).map(|(_, t)| t.clone()))
            .collect()
    }

    /// Reads the files again and checks those that changed: returns what to print (empty when
    /// nothing the report shows changed) and whether any file changed at all (its contents,
    /// a file added or removed). A file that cannot be read is reported once, and watched on.
    pub fn round(&mut self) -> (String, bool) {
        let order = list_files(&self.paths);
        let mut out = String::new();
        let mut changed = order != self.order;
        for p in &order {
            let bytes = std::fs::read(p).ok();
            let known = self.seen.get(p);
            if let Some((old_bytes, _)) = known {
                if *old_bytes == bytes {
                    continue;
                }
            }
            changed = true;
            let trace = crate::driver::check_path(p);
            match (known, &bytes) {
                (_, None) => {
                    let why = trace.unreadable.clone().unwrap_or_default();
                    let _ = writeln!(out, "error: {}: {why}; still watching", p.display());
                    // The last readable trace is kept to compare with when the file is back.
                    let last = known.map(|(_, t)| t.clone()).unwrap_or(trace);
                    self.seen.insert(p.clone(), (None, last));
                    continue;
                }
                (Some((_, old)), Some(_)) => {
                    if trace.unreadable.is_some() {
                        let _ = writeln!(
                            out,
                            "error: {}: {}; still watching",
                            p.display(),
                            trace.unreadable.as_deref().unwrap_or_default()
                        );
                    } else {
                        out.push_str(&report_changes(old, &trace));
                    }
                }
                (None, Some(_)) => {
                    out.push_str(&crate::render::text_file(&trace));
                }
            }
            self.seen.insert(p.clone(), (bytes, trace));
        }
        for p in &self.order {
            if !order.contains(p) {
                let _ = writeln!(out, "{}: removed; no longer checked", p.display());
                self.seen.remove(p);
            }
        }
        self.order = order;
        (out, changed)
    }
}

/// The script a handout carries in watch mode: every [`RELOAD_POLL_MS`] it loads the small
/// script `RELOAD_JS` beside the page (a `<script>` element may load a file beside a page
/// opened from a `file://` URL, where `fetch` may not), which says the version of the page
/// on disk; when that is not the version of the page shown, the page keeps its scroll
/// position in `sessionStorage` and reloads.
fn reload_script(version: &str, js_name: &str) -> String {
    let js = serde_json::to_string(js_name).unwrap_or_default();
    format!(
        r#"<script id="quatlab-watch">
(function () {{
  var version = "{version}", key = "quatlab-watch-scroll:" + location.pathname;
  var saved = sessionStorage.getItem(key);
  if (saved !== null) {{
    sessionStorage.removeItem(key);
    addEventListener("load", function () {{ scrollTo(0, +saved); }});
  }}
  window.quatlabWatchVersion = function (v) {{
    if (v !== version) {{
      sessionStorage.setItem(key, String(scrollY));
      location.reload();
    }}
  }};
  var n = 0, probe = null;
  setInterval(function () {{
    if (probe) probe.remove();
    probe = document.createElement("script");
    probe.src = {js} + "?" + (n++);
    document.head.appendChild(probe);
  }}, {RELOAD_POLL_MS});
}})();
</script>
"#
    )
}

/// The name of the version script beside the handout `out`: `OUT.reload.js`.
fn reload_js_path(out: &Path) -> PathBuf {
    let name = out
        .file_name()
        .map_or("handout.html".into(), |n| n.to_string_lossy().into_owned());
    out.with_file_name(format!("{name}.reload.js"))
}

/// A version of a page: a hash of its text (FNV-1a, 64 bits).
fn version_of(text: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// Adds the reload script to an HTML handout (before `</body>`, else at the end) and returns
/// the page with its version.
fn with_reload(html: &str, js_name: &str) -> (String, String) {
    let version = version_of(html);
    let script = reload_script(&version, js_name);
    let page = match html.rfind("</body>") {
        Some(i) => format!("{}{script}{}", &html[..i], &html[i..]),
        None => format!("{html}{script}"),
    };
    (page, version)
}

/// Writes the handout of `files` to `out` in watch mode: the HTML handout (failures marked, as
/// with `--allow-failures`), with the reload script, and its version script beside it.
/// Returns the note to print.
fn write_handout(
    paths: &[PathBuf],
    out: &Path,
    opts: &crate::doc::Options,
) -> Result<String, crate::cli::WriteError> {
    let (files, documents) = crate::handout::check_documents(paths);
    let opts = crate::doc::Options {
        allow_failures: true,
        ..opts.clone()
    };
    let h = crate::handout::Handout::with_prose(files, documents, &opts);
    let html = crate::handout::render(&h, crate::doc::Format::Html);
    let js = reload_js_path(out);
    let js_name = js
        .file_name()
        .map_or(String::new(), |n| n.to_string_lossy().into_owned());
    let (page, version) = with_reload(&html, &js_name);
    crate::cli::write_atomic(out, &page, paths)?;
    crate::cli::write_atomic(
        &js,
        &format!("window.quatlabWatchVersion && window.quatlabWatchVersion(\"{version}\");\n"),
        paths,
    )?;
    Ok(format!("wrote {}", out.display()))
}

/// Why the watch cannot run: the file system cannot be watched.
#[derive(Debug)]
pub enum WatchError {
    /// No watcher could be made.
    Watcher(notify::Error),
    /// A directory of the watched files cannot be watched.
    Directory(PathBuf, notify::Error),
    /// The file system's events stopped coming.
    Ended,
}

impl std::fmt::Display for WatchError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            WatchError::Watcher(e) => write!(f, "cannot watch the files: {e}"),
            WatchError::Directory(d, e) => write!(f, "cannot watch {}: {e}", d.display()),
            WatchError::Ended => write!(f, "the file watch ended"),
        }
    }
}

impl std::error::Error for WatchError {}

/// `quatlab watch`: prints the full report of `paths`, then, each time a file changes, what
/// changed; with `handout`, re-writes it after each round. Ends when `stop` is set (Ctrl-C).
/// Errors of the watch itself (the file system cannot be watched) end it with a message.
pub fn run(
    paths: &[PathBuf],
    handout: Option<&Path>,
    opts: &crate::doc::Options,
    stop: Arc<AtomicBool>,
    print: &mut dyn FnMut(&str),
) -> Result<(), WatchError> {
    use notify::{RecursiveMode, Watcher};
    let (w, files) = Watch::start(paths);
    let mut w = w;
    print(&crate::render::text_report(&files));
    let write = |print: &mut dyn FnMut(&str)| {
        if let Some(out) = handout {
            match write_handout(paths, out, opts) {
                Ok(note) => print(&format!("{note}\n")),
                Err(e) => print(&format!("error: {e}; still watching\n")),
            }
        }
    };
    write(print);
    let (tx, rx) = mpsc::channel();
    let mut watcher = notify::recommended_watcher(move |ev: notify::Result<notify::Event>| {
        if let Ok(ev) = ev {
            let _ = tx.send(ev.paths);
        }
    })
    .map_err(WatchError::Watcher)?;
    // Directories are watched, never a file's inode: an editor's atomic save replaces the
    // file by a rename, and the new file must be seen.
    let mut dirs: Vec<(PathBuf, RecursiveMode)> = Vec::new();
    for p in paths {
        let (dir, mode) = if p.is_dir() {
            (p.clone(), RecursiveMode::Recursive)
        } else {
            let d = match p.parent() {
                Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
                _ => PathBuf::from("."),
            };
            (d, RecursiveMode::NonRecursive)
        };
        if !dirs.iter().any(|(d, _)| *d == dir) {
            dirs.push((dir, mode));
        }
    }
    for (d, mode) in &dirs {
        watcher
            .watch(d, *mode)
            .map_err(|e| WatchError::Directory(d.clone(), e))?;
    }
    let ignored: Vec<PathBuf> = handout
        .map(|h| vec![h.to_path_buf(), reload_js_path(h)])
        .unwrap_or_default();
    let relevant = |evp: &[PathBuf]| {
        evp.iter().any(|e| {
            let name = e.file_name().map(|n| n.to_string_lossy().into_owned());
            !ignored.iter().any(|i| i.file_name() == e.file_name())
                && !name.is_some_and(|n| n.starts_with('.') && n.contains(".tmp-"))
        })
    };
    while !stop.load(Ordering::SeqCst) {
        match rx.recv_timeout(Duration::from_millis(100)) {
            Ok(evp) => {
                if !relevant(&evp) {
                    continue;
                }
                // Let the burst settle.
                while let Ok(_more) = rx.recv_timeout(DEBOUNCE) {}
                let (text, changed) = w.round();
                if !text.is_empty() {
                    print(&text);
                }
                // The handout shows prose too: any change re-writes it.
                if changed {
                    write(print);
                }
            }
            Err(mpsc::RecvTimeoutError::Timeout) => {}
            Err(mpsc::RecvTimeoutError::Disconnected) => return Err(WatchError::Ended),
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn changes_match_steps_by_their_text() {
        let old = crate::check::check_source(
            "n.proof",
            "angle θ\nclaim cos(2θ) = 2cos θ\nclaim sin(30°) = 1/2\nclaim 1 = 1\n",
        );
        let new = crate::check::check_source(
            "n.proof",
            "angle θ\n\nclaim cos(2θ) = 2cos²θ - 1\nclaim sin(30°) = 1/3\nclaim 2 = 2\n",
        );
        let text = report_changes(&old, &new);
        assert!(
            text.contains("n.proof:3: new, verified: cos(2θ) = 2cos²θ - 1\n"),
            "{text}"
        );
        assert!(
            text.contains("n.proof:4: new, refuted: sin(30°) = 1/3"),
            "{text}"
        );
        assert!(
            text.contains("n.proof:2: removed (was refuted): cos(2θ) = 2cos θ\n"),
            "{text}"
        );
        assert!(text.ends_with("; 2 verified, 1 refuted\n"), "{text}");
        // Nothing changed: nothing to print, even when lines moved.
        let moved = crate::check::check_source(
            "n.proof",
            "angle θ\n\n\nclaim cos(2θ) = 2cos θ\nclaim sin(30°) = 1/2\nclaim 1 = 1\n",
        );
        assert_eq!(report_changes(&old, &moved), "");
    }

    #[test]
    fn the_reload_script_goes_before_the_end_of_the_body() {
        let (page, v) = with_reload("<html><body><p>x</p></body></html>", "h.html.reload.js");
        assert!(page.contains(&format!("var version = \"{v}\"")));
        assert!(page.find("quatlab-watch").unwrap() < page.find("</body>").unwrap());
        assert_eq!(
            reload_js_path(Path::new("/t/h.html")),
            PathBuf::from("/t/h.html.reload.js")
        );
    }
}
