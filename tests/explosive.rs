//! Explosive inputs: whatever a file asks for, `quatlab check` ends with exit status 1 or 2
//! (never a signal or an abort), within 10 s of wall time, under a 2 GiB address-space limit,
//! and an error that comes from a limit names it.
//!
//! The inputs are the `explosive-*` files of `tests/data/err` (which the data-driven test checks
//! too) and larger ones generated here: those take seconds of honest work before a limit
//! stops them, so their outcome depends on the machine's speed and they are not snapshotted.
//! Runs are serialised, so that each one has the machine to itself as far as this test goes.

use quatlab::budget::{self, CountingAlloc, Limits};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::Mutex;
use std::time::{Duration, Instant};

// This test binary counts its allocations too, for the in-process tests at the end.
#[global_allocator]
static ALLOC: CountingAlloc = CountingAlloc;

/// The bound on every run: the requirement itself.
const WALL: Duration = Duration::from_secs(10);
/// The address-space limit of every run, in KiB (2 GiB).
const ADDRESS_SPACE_KIB: u64 = 2 * 1024 * 1024;
/// How long a run may take before the test gives up on it and kills it.
const KILL_AFTER: Duration = Duration::from_secs(120);

static SERIAL: Mutex<()> = Mutex::new(());

struct Run {
    /// The exit status, or `None` when a signal ended the process.
    code: Option<i32>,
    stdout: String,
    stderr: String,
    wall: Duration,
}

impl Run {
    fn describe(&self) -> String {
        let tail = |s: &str| {
            let s = s.trim_end();
            let start = s.len().saturating_sub(3000);
            let start = (start..=s.len())
                .find(|i| s.is_char_boundary(*i))
                .unwrap_or(s.len());
            s[start..].to_string()
        };
        format!(
            "exit {:?} after {:.2?}\n--- stdout (end)\n{}\n--- stderr (end)\n{}",
            self.code,
            self.wall,
            tail(&self.stdout),
            tail(&self.stderr)
        )
    }
}

fn scratch_dir() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("quatlab-explosive-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a scratch directory");
    dir
}

/// Runs `quatlab ARGS` under the address-space limit, from the crate root, with its output in
/// files (so that a long report cannot block it on a full pipe).
fn quatlab(name: &str, args: &[&str]) -> Run {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let dir = scratch_dir();
    let out_path = dir.join(format!("{name}.out"));
    let err_path = dir.join(format!("{name}.err"));
    let out = std::fs::File::create(&out_path).expect("an output file");
    let err = std::fs::File::create(&err_path).expect("an error file");
    let start = Instant::now();
    let mut child = Command::new("sh")
        .arg("-c")
        .arg(format!(
            "ulimit -v {ADDRESS_SPACE_KIB} && exec \"$0\" \"$@\""
        ))
        .arg(env!("CARGO_BIN_EXE_quatlab"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdin(Stdio::null())
        .stdout(out)
        .stderr(err)
        .spawn()
        .expect("sh runs");
    let status = loop {
        if let Some(s) = child.try_wait().expect("the child can be waited for") {
            break s;
        }
        if start.elapsed() > KILL_AFTER {
            let _ = child.kill();
            let _ = child.wait();
            panic!("quatlab {args:?} still runs after {KILL_AFTER:?}");
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    let wall = start.elapsed();
    Run {
        code: status.code(),
        stdout: std::fs::read_to_string(&out_path).unwrap_or_default(),
        stderr: std::fs::read_to_string(&err_path).unwrap_or_default(),
        wall,
    }
}

/// The messages of the `error` steps of a JSON report.
fn error_messages(json: &str) -> Vec<String> {
    let v: serde_json::Value = serde_json::from_str(json).unwrap_or_else(|e| {
        panic!("the report is JSON ({e}): {json}");
    });
    let mut out = Vec::new();
    for f in v["files"].as_array().into_iter().flatten() {
        for s in f["steps"].as_array().into_iter().flatten() {
            if s["verdict"] == "error" {
                out.push(s["message"].as_str().unwrap_or("").to_string());
            }
        }
    }
    out
}

fn summary(json: &str, key: &str) -> u64 {
    let v: serde_json::Value = serde_json::from_str(json).unwrap_or_default();
    v["summary"][key].as_u64().unwrap_or(0)
}

/// Whether a message names the limit that stopped the computation.
fn names_a_limit(m: &str) -> bool {
    let flagged = (m.contains("memory limit") && m.contains("--max-memory"))
        || (m.contains("time limit") && m.contains("--max-seconds"));
    flagged
        || m.contains("work limit of")
        || m.contains("exceeds the limit of")
        || m.contains("exceeds its limit of")
        || m.contains("too many")
        // A definition that hit a limit makes the statements that use it errors too.
        || m.contains("could not be used")
}

/// Checks `path` (with extra arguments) and asserts the contract: status 1 or 2, within
/// [`WALL`], and every error step naming a limit. Returns the JSON report.
fn check_explosive(path: &Path, extra: &[&str]) -> String {
    let shown = path.display().to_string();
    let name = path
        .file_stem()
        .map_or_else(|| "input".into(), |s| s.to_string_lossy().into_owned());
    let mut args = vec!["check", "--format", "json"];
    args.extend_from_slice(extra);
    args.push(&shown);
    let run = quatlab(&name, &args);
    eprintln!("{name}: exit {:?} in {:.2?}", run.code, run.wall);
    assert!(
        matches!(run.code, Some(1 | 2)),
        "{shown}: not exit status 1 or 2\n{}",
        run.describe()
    );
    assert!(
        run.wall < WALL,
        "{shown}: took longer than {WALL:?}\n{}",
        run.describe()
    );
    for m in error_messages(&run.stdout) {
        assert!(
            names_a_limit(&m),
            "{shown}: an error that names no limit: {m}"
        );
    }
    run.stdout
}

fn corpus() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/err");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("tests/data/err")
        .flatten()
        .map(|e| e.path())
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("explosive-") && n.ends_with(".proof"))
        })
        .collect();
    files.sort();
    files
}

/// Writes a scratch file atomically: tests run in parallel and several of them write (and
/// read) the same file, so it is written under a name private to this thread and renamed into
/// place; a reader never sees it truncated.
fn write(name: &str, text: &str) -> PathBuf {
    let dir = scratch_dir();
    let p = dir.join(name);
    let private = dir.join(format!("{name}.{:?}.tmp", std::thread::current().id()));
    std::fs::write(&private, text).expect("a scratch file");
    std::fs::rename(&private, &p).expect("a scratch file renamed into place");
    p
}

fn names(prefix: &str, n: usize) -> Vec<String> {
    (1..=n).map(|i| format!("{prefix}{i}")).collect()
}

/// A square matrix of free scalars, and their declaration.
fn free_matrix(n: usize) -> (String, String) {
    let mut decl = Vec::new();
    let mut rows = Vec::new();
    for r in 1..=n {
        let row: Vec<String> = (1..=n).map(|c| format!("m{r}x{c}")).collect();
        decl.extend(row.iter().cloned());
        rows.push(format!("[{}]", row.join(", ")));
    }
    (
        format!("scalar {}", decl.join(", ")),
        format!("[{}]", rows.join(", ")),
    )
}

// ----- the corpus, with the default limits -----

#[test]
fn every_explosive_file_of_the_corpus_ends_quickly_with_a_limit() {
    let files = corpus();
    assert!(
        files.len() >= 7,
        "the corpus is in tests/data/err: {files:?}"
    );
    for f in &files {
        let json = check_explosive(f, &[]);
        // Every file of the corpus is stopped by a limit today; a checker that refutes the
        // false ones early would exit 1 without one, which the contract allows.
        let errors = error_messages(&json);
        assert!(
            !errors.is_empty() || summary(&json, "refuted") > 0,
            "{}: neither a limit nor a refutation\n{json}",
            f.display()
        );
    }
}

#[test]
fn the_statement_after_a_memory_limit_starts_afresh() {
    let f =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/err/explosive-conjugate-12.proof");
    let json = check_explosive(&f, &[]);
    let errors = error_messages(&json);
    assert_eq!(errors.len(), 1, "{json}");
    assert!(errors[0].contains("memory limit of 1 GiB"), "{json}");
    assert_eq!(summary(&json, "verified"), 1, "{json}");
}

// ----- larger inputs, generated -----

/// Statements that run for seconds of honest work before a limit stops them get a 5 s time
/// limit here, so that the 10 s bound on the whole run holds with room to spare on a loaded
/// machine.
const SLOW: &[&str] = &["--max-seconds", "5"];

#[test]
fn huge_powers_of_products_end_within_the_limits() {
    for (name, text) in [
        ("power-64", "quaternion p, q\nclaim (p q)^64 = p^64 q^64\n"),
        ("power-16", "quaternion p, q\nclaim (p q)^16 = p^16 q^16\n"),
        // True, so that no evaluation at a point can end it early.
        (
            "power-16-true",
            // (`p` by its parts, which the laws of the algebra do not model: it is expanded.)
            "quaternion p, q\nclaim ((p_v, p_w) q)^16 = (p_v, p_w) (q (p_v, p_w))^15 q\n",
        ),
        (
            "power-rational",
            "scalar x, y, z\nclaim (x + y + z + 1/3)^64 = ((x + y + z + 1/3)^32)^2\n",
        ),
    ] {
        let json = check_explosive(&write(&format!("{name}.proof"), text), SLOW);
        assert_eq!(
            summary(&json, "verified"),
            0,
            "{name}: these are far beyond the limits\n{json}"
        );
    }
}

#[test]
fn true_explosive_identities_end_within_the_limits() {
    let q = names("q", 40);
    let product40 = format!("quaternion {}\nclaim {} = q1\n", q.join(", "), q.join(" "));
    let conj = |n: usize| {
        let q = names("q", n);
        let rev: Vec<String> = q.iter().rev().map(|x| format!("{x}*")).collect();
        format!(
            "quaternion {}\nclaim ({})* = {}\n",
            q.join(", "),
            q.join(" "),
            rev.join(" ")
        )
    };
    let norm = |n: usize| {
        let q = names("q", n);
        let norms: Vec<String> = q.iter().map(|x| format!("|{x}|²")).collect();
        format!(
            "quaternion {}\nclaim |{}|² = {}\n",
            q.join(", "),
            q.join(" "),
            norms.join(" ")
        )
    };
    // The laws of the algebra decide the conjugate and the norm without expanding them; written
    // with the first factor by its parts (which the laws do not model), they are expanded and
    // end at a limit.
    let parts = |t: String| {
        t.replacen("claim (q1 ", "claim ((q1_v, q1_w) ", 1)
            .replacen("claim |q1 ", "claim |(q1_v, q1_w) ", 1)
    };
    for (name, text) in [
        ("product-40", product40),
        ("conjugate-14-parts", parts(conj(14))),
        ("norm-12-parts", parts(norm(12))),
    ] {
        assert!(text.contains("q1_v") || name == "product-40", "{text}");
        check_explosive(&write(&format!("{name}.proof"), &text), SLOW);
    }
    for (name, text) in [("conjugate-14", conj(14)), ("norm-12", norm(12))] {
        let run = quatlab(
            name,
            &[
                "check",
                &write(&format!("{name}.proof"), &text).display().to_string(),
            ],
        );
        assert_eq!(run.code, Some(0), "{}", run.describe());
        assert!(run.wall < Duration::from_secs(2), "{}", run.describe());
    }
}

#[test]
fn large_symbolic_determinants_end_within_the_limits() {
    for n in [9, 10, 11] {
        let (decl, m) = free_matrix(n);
        let text = format!("{decl}\nclaim det({m}) = det(transpose({m}))\n");
        check_explosive(&write(&format!("det-{n}.proof"), &text), SLOW);
    }
}

#[test]
fn doubled_definitions_cost_their_length() {
    // Each definition is evaluated once where it is used, so a24 = a23 a23 = 1^(2^24) is 24
    // products, not 2^24: the chain and a claim about it end at once.
    let mut text = String::from("let a0 = 1\n");
    for i in 1..=24 {
        text.push_str(&format!("let a{i} = a{} a{}\n", i - 1, i - 1));
    }
    text.push_str("claim a24 = 1\n");
    let path = write("constant-doubling.proof", &text);
    let shown = path.display().to_string();
    let run = quatlab(
        "constant-doubling",
        &["check", "--format", "json", "--max-seconds", "0.5", &shown],
    );
    assert_eq!(run.code, Some(0), "{}", run.describe());
    assert_eq!(summary(&run.stdout, "verified"), 1, "{}", run.stdout);
    assert!(run.wall < WALL, "{}", run.describe());
}

#[test]
fn a_huge_value_is_shown_abbreviated() {
    let q = names("q", 10);
    let text = format!("quaternion {}\nshow {}\n", q.join(", "), q.join(" "));
    let path = write("show-10.proof", &text);
    let run = quatlab("show-10", &["check", &path.display().to_string()]);
    assert_eq!(run.code, Some(0), "{}", run.describe());
    assert!(run.wall < WALL, "{}", run.describe());
    assert!(
        run.stdout.contains("… (262144 terms in all)"),
        "{}",
        run.describe()
    );
    assert!(run.stdout.len() < 4 << 20, "{} bytes", run.stdout.len());
}

#[test]
fn a_power_of_a_huge_numerator_over_a_huge_denominator_is_refused_before_it_is_computed() {
    // The base is close to 1, so its f64 size says nothing; its exact size is about 2000
    // binary digits, and the 10,000th power would have 2·10⁷.
    let text = "claim ((2^1000 + 1)/2^1000)^10000 = 1\nclaim ((2^1000 + 1)/2^1000)^64 = ((2^1000 + 1)/2^1000)^64\nclaim ((3^500 + 1)/3^500)^(-5000) = 1\n";
    let path = write("power-near-one.proof", text);
    let run = quatlab(
        "power-near-one",
        &["check", "--format", "json", &path.display().to_string()],
    );
    assert_eq!(run.code, Some(1), "{}", run.describe());
    assert!(run.wall < Duration::from_secs(5), "{}", run.describe());
    let errors = error_messages(&run.stdout);
    assert_eq!(errors.len(), 2, "{}", run.stdout);
    for m in &errors {
        assert!(
            m.contains("too large to write down exactly"),
            "not refused by the size guard: {m}"
        );
    }
    // The 64th power is below the guard and is computed.
    assert_eq!(summary(&run.stdout, "verified"), 1, "{}", run.stdout);
}

#[test]
fn a_huge_witness_is_elided_in_the_text_report_and_exact_in_the_json() {
    // 2^12000 has 3613 decimal digits.
    let text = "claim (2^1000)^12 = 1\nshow (2^1000)^12\n";
    let path = write("huge-witness.proof", text);
    let shown = path.display().to_string();
    let run = quatlab("huge-witness", &["check", &shown]);
    assert_eq!(run.code, Some(1), "{}", run.describe());
    let digits = num_digits_of_two_to(12000);
    let (head, tail) = (&digits[..4], &digits[digits.len() - 4..]);
    let elided = format!("{head}…{tail} ({} digits)", digits.len());
    assert!(
        run.stdout.contains(&format!("lhs = {elided}")),
        "{}",
        run.stdout
    );
    assert!(
        run.stdout.contains(&format!("exact: {elided}")),
        "{}",
        run.stdout
    );
    assert!(!run.stdout.contains(&digits), "the text report is elided");
    assert!(run.stdout.len() < 4000, "{} bytes", run.stdout.len());
    let json = quatlab("huge-witness-json", &["check", "--format", "json", &shown]);
    let v: serde_json::Value = serde_json::from_str(&json.stdout).expect("JSON");
    let step = &v["files"][0]["steps"][0];
    assert_eq!(step["verdict"], "refuted", "{}", json.stdout);
    assert_eq!(step["witness"]["lhs"].as_str(), Some(digits.as_str()));
    assert_eq!(
        v["files"][0]["shows"][0]["exact"].as_str(),
        Some(digits.as_str())
    );
}

/// The decimal digits of `2^n`, by schoolbook doubling (independent of the checker).
fn num_digits_of_two_to(n: u32) -> String {
    let mut d: Vec<u8> = vec![1]; // least significant first
    for _ in 0..n {
        let mut carry = 0;
        for x in d.iter_mut() {
            let y = *x * 2 + carry;
            *x = y % 10;
            carry = y / 10;
        }
        if carry > 0 {
            d.push(carry);
        }
    }
    d.iter().rev().map(|x| char::from(b'0' + x)).collect()
}

#[test]
fn a_file_of_three_thousand_claims_ends_quickly() {
    let mut text = String::from("scalar a, b\nquaternion p, q\n");
    for _ in 0..1000 {
        text.push_str("claim (a + b)^2 = a^2 + 2 a b + b^2\n");
        text.push_str("claim (a + b)^2 = a^2 + b^2\n");
        text.push_str("claim (p q)* = q* p*\n");
    }
    let json = check_explosive(&write("claims-3000.proof", &text), &[]);
    assert_eq!(summary(&json, "verified"), 2000, "{json}");
    assert_eq!(summary(&json, "refuted"), 1000, "{json}");
}

// ----- the flags -----

/// A large computation that holds: the determinant of an 8×8 matrix of free scalars (40320
/// terms), which needs a few hundred megabytes and a few seconds.
fn det8() -> PathBuf {
    let (decl, m) = free_matrix(8);
    write(
        "det-8.proof",
        &format!("{decl}\nclaim det({m}) = det(transpose({m}))\nclaim 1 + 1 = 2\n"),
    )
}

#[test]
fn a_large_computation_within_the_limits_is_not_stopped() {
    let run = quatlab(
        "det-8-default",
        &["check", "--format", "json", &det8().display().to_string()],
    );
    assert_eq!(run.code, Some(0), "{}", run.describe());
    assert_eq!(summary(&run.stdout, "verified"), 2, "{}", run.describe());
}

#[test]
fn max_memory_sets_the_memory_limit() {
    let json = check_explosive(&det8(), &["--max-memory", "64M"]);
    let errors = error_messages(&json);
    assert_eq!(errors.len(), 1, "{json}");
    assert!(
        errors[0].contains("memory limit of 64 MiB") && errors[0].contains("--max-memory"),
        "{json}"
    );
    // The rest of the file is still checked.
    assert_eq!(summary(&json, "verified"), 1, "{json}");
}

#[test]
fn max_seconds_sets_the_time_limit() {
    let json = check_explosive(&det8(), &["--max-seconds", "0.2"]);
    let errors = error_messages(&json);
    assert_eq!(errors.len(), 1, "{json}");
    assert!(
        errors[0].contains("time limit of 0.2 s") && errors[0].contains("--max-seconds"),
        "{json}"
    );
    assert_eq!(summary(&json, "verified"), 1, "{json}");
}

#[test]
fn show_and_handout_take_the_limits_too() {
    let run = quatlab(
        "show-limits",
        &[
            "show",
            "--max-seconds",
            "0.5",
            "--decl",
            "scalar x, y, z",
            "(x + y + z + 1/3)^64 - ((x + y + z + 1/3)^32)^2",
        ],
    );
    assert_eq!(run.code, Some(1), "{}", run.describe());
    assert!(
        run.stdout.contains("limit of"),
        "the value is an error naming a limit\n{}",
        run.describe()
    );
    assert!(run.wall < WALL, "{}", run.describe());
    let out = scratch_dir().join("handout.html");
    let run = quatlab(
        "handout-limits",
        &[
            "handout",
            "--max-memory",
            "256M",
            "--max-seconds",
            "5",
            "--no-figures",
            "--allow-failures",
            "-o",
            &out.display().to_string(),
            "tests/data/err/explosive-power.proof",
        ],
    );
    assert_eq!(run.code, Some(0), "{}", run.describe());
    assert!(run.wall < WALL, "{}", run.describe());
}

#[test]
fn bad_limits_are_usage_errors() {
    for args in [
        ["--max-memory", "12 parsecs"],
        ["--max-memory", "1K"],
        ["--max-seconds", "0"],
        ["--max-seconds", "soon"],
    ] {
        let mut all = vec!["check"];
        all.extend_from_slice(&args);
        all.push("proofs");
        let run = quatlab("bad-flag", &all);
        assert_eq!(run.code, Some(2), "{args:?}\n{}", run.describe());
        assert!(run.stderr.contains(args[0]), "{args:?}\n{}", run.describe());
    }
}

// ----- in process, with the counting allocator -----

#[test]
fn the_counting_allocator_counts_per_thread() {
    assert!(budget::counting());
    let before = budget::thread_heap_bytes().unwrap_or(0);
    let v: Vec<u8> = Vec::with_capacity(8 << 20);
    let during = budget::thread_heap_bytes().unwrap_or(0);
    assert!(during - before >= 8 << 20, "{before} → {during}");
    // Another thread's allocations are its own.
    let other = std::thread::spawn(|| {
        let start = budget::thread_heap_bytes().unwrap_or(0);
        let w: Vec<u8> = Vec::with_capacity(1 << 20);
        let d = budget::thread_heap_bytes().unwrap_or(0) - start;
        drop(w);
        d
    })
    .join()
    .unwrap_or(0);
    assert!(other >= 1 << 20);
    let after_other = budget::thread_heap_bytes().unwrap_or(0);
    assert!(after_other - during < 1 << 20, "{during} → {after_other}");
    drop(v);
    let after = budget::thread_heap_bytes().unwrap_or(0);
    assert!(after - before < 1 << 20, "{before} → {after}");
}

#[test]
fn the_memory_limit_holds_in_process() {
    let limits = Limits {
        max_memory: 64 << 20,
        max_time: Duration::from_secs(10),
    };
    let q = names("q", 12);
    let rev: Vec<String> = q.iter().rev().map(|x| format!("{x}*")).collect();
    let src = format!(
        "quaternion {}\nclaim ({})* = {}\nclaim (q1 q2)* = q2* q1*\n",
        q.join(", "),
        q.join(" "),
        rev.join(" ")
    );
    let start = budget::thread_heap_bytes().unwrap_or(0);
    // Decided by expansion: the laws of the algebra would decide it without expanding.
    let t = budget::with_limits(limits, || {
        quatlab::laws::without_laws(|| quatlab::check::check_source("conjugate-12", &src))
    });
    let steps: Vec<_> = t.steps().collect();
    assert_eq!(steps.len(), 2);
    assert_eq!(steps[0].verdict, quatlab::check::Verdict::Error);
    assert!(
        steps[0].message.contains("memory limit of 64 MiB"),
        "{}",
        steps[0].message
    );
    assert_eq!(steps[1].verdict, quatlab::check::Verdict::Verified);
    // Everything the statement held is freed again.
    drop(t);
    let end = budget::thread_heap_bytes().unwrap_or(0);
    assert!(end - start < 8 << 20, "{start} → {end}");
}
