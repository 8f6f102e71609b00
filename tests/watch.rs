//! `quatlab watch`: a running watch on a temporary directory, its files changed in place and by
//! an editor's atomic save (write a temporary file, rename it over the file), the change lines
//! it prints, the handout it re-writes, a file that disappears, and Ctrl-C. Every wait polls the
//! output with a deadline; nothing sleeps for long.
//!
//! The handout's reload is shown in Debian's headless `chromium`, read through its DevTools
//! endpoint (`/json/list`, the title of each open page): the page written by the watch, opened
//! from a `file://` URL before a change, shows the changed document's title afterwards, while a
//! copy without the reload script, opened and rewritten the same way, still shows the old one.
//! Without chromium that test is skipped with a message, and fails when `CI=true`.

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// How long any one expected line may take to appear.
const DEADLINE: Duration = Duration::from_secs(30);

fn tempdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("quatlab-watch-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("a temporary directory");
    d
}

/// A running `quatlab watch` and everything it has printed so far.
struct Running {
    child: Child,
    out: Arc<Mutex<String>>,
    err: Arc<Mutex<String>>,
    /// How much of the output the last wait consumed.
    seen: usize,
}

fn collect(r: impl std::io::Read + Send + 'static) -> Arc<Mutex<String>> {
    let buf = Arc::new(Mutex::new(String::new()));
    let b = buf.clone();
    std::thread::spawn(move || {
        for line in BufReader::new(r).lines().map_while(Result::ok) {
            let mut g = b.lock().unwrap();
            g.push_str(&line);
            g.push('\n');
        }
    });
    buf
}

impl Running {
    fn start(args: &[&str], dir: &Path) -> Running {
        let mut child = Command::new(env!("CARGO_BIN_EXE_quatlab"))
            .arg("watch")
            .args(args)
            .current_dir(dir)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("quatlab watch starts");
        let out = collect(child.stdout.take().unwrap());
        let err = collect(child.stderr.take().unwrap());
        Running {
            child,
            out,
            err,
            seen: 0,
        }
    }

    /// Waits until the output after what earlier waits consumed contains `needle`; returns that
    /// new output up to the end of the line holding it.
    fn wait_for(&mut self, needle: &str) -> String {
        let start = Instant::now();
        loop {
            {
                let out = self.out.lock().unwrap();
                if let Some(i) = out[self.seen..].find(needle) {
                    let from = self.seen;
                    let end = out[from + i..]
                        .find('\n')
                        .map_or(out.len(), |j| from + i + j + 1);
                    self.seen = end;
                    return out[from..end].to_string();
                }
            }
            if start.elapsed() > DEADLINE {
                let _ = self.child.kill();
                panic!(
                    "`{needle}` did not appear; output:\n{}\nstderr:\n{}",
                    self.out.lock().unwrap(),
                    self.err.lock().unwrap()
                );
            }
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    /// Ctrl-C: the process ends by itself with status 0.
    fn interrupt(mut self) -> String {
        let pid = self.child.id().to_string();
        let sent = Command::new("kill").args(["-INT", &pid]).status();
        assert!(sent.is_ok_and(|s| s.success()), "kill -INT");
        let start = Instant::now();
        loop {
            if let Some(status) = self.child.try_wait().unwrap() {
                assert!(status.success(), "{status:?}");
                break;
            }
            if start.elapsed() > DEADLINE {
                let _ = self.child.kill();
                panic!("the watch did not end on SIGINT");
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        std::thread::sleep(Duration::from_millis(50));
        let err = self.err.lock().unwrap().clone();
        err
    }
}

impl Drop for Running {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// An editor's atomic save: the new text in a temporary file, renamed over the file.
fn save_atomically(path: &Path, text: &str) {
    let tmp = path.with_extension("swp-tmp");
    std::fs::write(&tmp, text).unwrap();
    std::fs::rename(&tmp, path).unwrap();
}

#[test]
fn a_watch_prints_what_changed_and_rewrites_the_handout() {
    let dir = tempdir("dir");
    let src = dir.join("notes");
    let out = dir.join("out");
    std::fs::create_dir_all(&src).unwrap();
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(
        src.join("a.proof"),
        "let c = 1/2\nclaim sin(30°) = c\nclaim cos(60°) = 1/2\n",
    )
    .unwrap();
    let mut w = Running::start(&["notes", "--handout", "out/h.html"], &dir);
    // The full report first, then the handout.
    let first = w.wait_for("summary: 2 verified, 0 refuted");
    assert!(first.starts_with("file: notes/a.proof\n"), "{first}");
    w.wait_for("wrote out/h.html");
    let h1 = std::fs::read_to_string(out.join("h.html")).unwrap();
    assert!(h1.contains(r#"<script id="quatlab-watch">"#));
    let js = std::fs::read_to_string(out.join("h.html.reload.js")).unwrap();
    assert!(js.starts_with("window.quatlabWatchVersion"), "{js}");

    // Changed in place: the `let` makes the step below it false, its text unchanged.
    std::fs::write(
        src.join("a.proof"),
        "let c = 1/3\nclaim sin(30°) = c\nclaim cos(60°) = 1/2\n",
    )
    .unwrap();
    let lines = w.wait_for("notes/a.proof: 1 step changed");
    assert_eq!(
        lines,
        "notes/a.proof:2: now refuted (was verified): sin(30°) = c — the two sides differ at the witness point\n\
         notes/a.proof:2:   witness: no symbols; lhs = 1/2, rhs = 1/3\n\
         notes/a.proof: 1 step changed — line 2 now refuted; 1 verified, 1 refuted\n"
    );
    w.wait_for("wrote out/h.html");
    let h2 = std::fs::read_to_string(out.join("h.html")).unwrap();
    assert_ne!(h1, h2, "the handout is re-written");
    let js2 = std::fs::read_to_string(out.join("h.html.reload.js")).unwrap();
    assert_ne!(js, js2, "with a new version");

    // An atomic save that fixes the step, moves it and adds one.
    save_atomically(
        &src.join("a.proof"),
        "let c = 1/2\n\nclaim sin(30°) = c\nclaim cos(60°) = 1/2\nclaim i j = k\n",
    );
    let lines = w.wait_for("notes/a.proof: 2 steps changed");
    assert_eq!(
        lines,
        "notes/a.proof:3: now verified (was refuted): sin(30°) = c\n\
         notes/a.proof:5: new, verified: i j = k\n\
         notes/a.proof: 2 steps changed — line 3 now verified, line 5 new (verified); 3 verified\n"
    );
    w.wait_for("wrote out/h.html");

    // A new file in the directory is reported whole; a removed one is named.
    std::fs::write(src.join("b.proof"), "claim 1 + 1 = 3\n").unwrap();
    let lines = w.wait_for("summary: 0 verified, 1 refuted");
    assert!(lines.contains("file: notes/b.proof"), "{lines}");
    std::fs::remove_file(src.join("b.proof")).unwrap();
    w.wait_for("notes/b.proof: removed; no longer checked");

    // A removed step, and a syntax error.
    std::fs::write(
        src.join("a.proof"),
        "let c = 1/2\nclaim sin(30°) = c\nclaim cos(60°) = \n",
    )
    .unwrap();
    let lines = w.wait_for("notes/a.proof: 2 steps changed");
    assert!(lines.contains("syntax error:\n"), "{lines}");
    assert!(
        lines.contains("notes/a.proof:4: removed (was verified): cos(60°) = 1/2\n"),
        "{lines}"
    );

    let err = w.interrupt();
    assert!(err.contains("watch: stopped"), "{err}");
    let leftovers: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".tmp-"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_watched_file_that_disappears_is_an_error_and_the_watch_goes_on() {
    let dir = tempdir("file");
    std::fs::write(dir.join("n.proof"), "claim 2 + 2 = 4\n").unwrap();
    let mut w = Running::start(&["n.proof"], &dir);
    w.wait_for("summary: 1 verified");
    std::fs::remove_file(dir.join("n.proof")).unwrap();
    let line = w.wait_for("still watching");
    assert!(
        line.trim_start()
            .starts_with("error: n.proof: cannot read the file"),
        "{line}"
    );
    // Back, and compared with the last trace that could be read.
    save_atomically(&dir.join("n.proof"), "claim 2 + 2 = 5\n");
    let lines = w.wait_for("n.proof: 2 steps changed");
    assert!(
        lines.contains("n.proof:1: new, refuted: 2 + 2 = 5"),
        "{lines}"
    );
    assert!(
        lines.contains("n.proof:1: removed (was verified): 2 + 2 = 4"),
        "{lines}"
    );
    // A handout written without watch never carries the script.
    let h = Command::new(env!("CARGO_BIN_EXE_quatlab"))
        .args(["handout", "--allow-failures", "n.proof"])
        .current_dir(&dir)
        .output()
        .unwrap();
    let html = String::from_utf8_lossy(&h.stdout);
    assert!(html.contains("<html") && !html.contains("quatlab-watch"));
    assert!(w.interrupt().contains("watch: stopped"));
    let _ = std::fs::remove_dir_all(&dir);
}

fn chromium() -> Option<PathBuf> {
    ["chromium", "chromium-browser", "google-chrome"]
        .iter()
        .find(|b| {
            Command::new(b)
                .arg("--version")
                .output()
                .is_ok_and(|o| o.status.success())
        })
        .map(PathBuf::from)
}

/// A headless chromium showing `page`, with its DevTools endpoint on a port it chose.
struct Browser {
    child: Child,
    port: u16,
}

impl Browser {
    fn open(bin: &Path, page: &Path, profile: &Path) -> Browser {
        let mut child = Command::new(bin)
            .args([
                "--headless",
                "--no-sandbox",
                "--disable-gpu",
                "--remote-debugging-port=0",
            ])
            .arg(format!("--user-data-dir={}", profile.display()))
            .arg(format!("file://{}", page.display()))
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("chromium starts");
        // "DevTools listening on ws://127.0.0.1:PORT/…" on standard error.
        let err = collect(child.stderr.take().unwrap());
        let start = Instant::now();
        let port = loop {
            let text = err.lock().unwrap().clone();
            if let Some(rest) = text.split("DevTools listening on ws://127.0.0.1:").nth(1) {
                let digits: String = rest.chars().take_while(|c| c.is_ascii_digit()).collect();
                if let Ok(p) = digits.parse() {
                    break p;
                }
            }
            if start.elapsed() > DEADLINE {
                let _ = child.kill();
                panic!("chromium gave no DevTools port: {text}");
            }
            std::thread::sleep(Duration::from_millis(50));
        };
        Browser { child, port }
    }

    /// The title of the page at `url` as the browser shows it now.
    fn title(&self, url: &str) -> Option<String> {
        use std::io::{Read, Write};
        let mut s = std::net::TcpStream::connect(("127.0.0.1", self.port)).ok()?;
        s.set_read_timeout(Some(Duration::from_secs(5))).ok()?;
        write!(
            s,
            "GET /json/list HTTP/1.1\r\nHost: 127.0.0.1:{}\r\nConnection: close\r\n\r\n",
            self.port
        )
        .ok()?;
        // The endpoint keeps the connection open: read the headers, then Content-Length bytes.
        let mut data = Vec::new();
        let mut buf = [0u8; 65536];
        let json = loop {
            let n = s.read(&mut buf).ok()?;
            if n == 0 {
                return None;
            }
            data.extend_from_slice(&buf[..n]);
            let text = String::from_utf8_lossy(&data).into_owned();
            let Some((head, body)) = text.split_once("\r\n\r\n") else {
                continue;
            };
            let len: usize = head
                .lines()
                .find_map(|l| {
                    l.to_ascii_lowercase()
                        .strip_prefix("content-length:")
                        .map(|v| v.trim().to_string())
                })
                .and_then(|v| v.parse().ok())?;
            if body.len() >= len {
                break body.to_string();
            }
        };
        let pages: serde_json::Value = serde_json::from_str(&json).ok()?;
        pages.as_array()?.iter().find_map(|p| {
            (p["url"] == url).then(|| p["title"].as_str().unwrap_or_default().to_string())
        })
    }

    /// Waits until the page at `url` has the title `want`; false at the deadline.
    fn wait_title(&self, url: &str, want: &str, within: Duration) -> bool {
        let start = Instant::now();
        while start.elapsed() < within {
            if self.title(url).as_deref() == Some(want) {
                return true;
            }
            std::thread::sleep(Duration::from_millis(100));
        }
        false
    }
}

impl Drop for Browser {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn without_script(html: &str) -> String {
    let (Some(a), Some(b)) = (
        html.find(r#"<script id="quatlab-watch">"#),
        html.find("</script>"),
    ) else {
        return html.to_string();
    };
    format!("{}{}", &html[..a], &html[b + "</script>".len()..])
}

#[test]
fn the_handout_reloads_itself_in_chromium() {
    let Some(bin) = chromium() else {
        if std::env::var("CI").is_ok_and(|v| v == "true") {
            panic!("chromium is missing; .ci/run installs it");
        }
        eprintln!("skipped: chromium is missing");
        return;
    };
    let dir = tempdir("browser");
    std::fs::create_dir_all(dir.join("control")).unwrap();
    std::fs::write(dir.join("n.proof"), "title: First\nclaim cos(60°) = 1/2\n").unwrap();
    let mut w = Running::start(&["n.proof", "--handout", "h.html"], &dir);
    w.wait_for("wrote h.html");
    let control = dir.join("control/h.html");
    let copy = |w: &Path| {
        let html = std::fs::read_to_string(w).unwrap();
        std::fs::write(&control, without_script(&html)).unwrap();
    };
    copy(&dir.join("h.html"));
    // Both pages open, each in a browser of its own, showing the first title.
    let page = dir.join("h.html");
    let (url, control_url) = (
        format!("file://{}", page.display()),
        format!("file://{}", control.display()),
    );
    let shown = Browser::open(&bin, &page, &dir.join("profile-1"));
    let still = Browser::open(&bin, &control, &dir.join("profile-2"));
    assert!(shown.wait_title(&url, "First", DEADLINE), "the page opens");
    assert!(
        still.wait_title(&control_url, "First", DEADLINE),
        "the control opens"
    );
    // The document changes; the watch re-writes the page, the control is re-written too.
    save_atomically(
        &dir.join("n.proof"),
        "title: Second\nclaim cos(60°) = 1/2\n",
    );
    w.wait_for("wrote h.html");
    copy(&page);
    assert!(
        shown.wait_title(&url, "Second", DEADLINE),
        "the watched page reloads itself: {:?}",
        shown.title(&url)
    );
    // Given the same time and more, the page without the script still shows the old document.
    std::thread::sleep(Duration::from_secs(2));
    assert_eq!(
        still.title(&control_url).as_deref(),
        Some("First"),
        "a page without the script does not reload"
    );
    assert!(w.interrupt().contains("watch: stopped"));
    let _ = std::fs::remove_dir_all(&dir);
}
