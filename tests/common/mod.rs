//! Helpers shared by the integration tests: snapshot settings, paths, the CLI and scratch
//! directories. Each test crate uses some of them.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;

/// The path relative to the crate root, as a user would type it (and as traces show it).
pub fn rel(path: &Path) -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    path.strip_prefix(root)
        .unwrap_or(path)
        .display()
        .to_string()
}

/// Snapshots go to the top-level `snapshots/`, named by test and input file only.
pub fn snapshot_settings() -> insta::Settings {
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path("../snapshots");
    settings.set_prepend_module_to_snapshot(false);
    settings
}

/// The crate's root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Runs `quatlab ARGS` in the crate's root: (status, stdout, stderr).
pub fn run(args: &[&str]) -> (i32, String, String) {
    let out = quatlab(args, &root());
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Runs the `quatlab` binary with `args` in the directory `dir`.
pub fn quatlab(args: &[&str], dir: &Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_quatlab"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap_or_else(|e| panic!("cannot run quatlab: {e}"))
}

/// An empty scratch directory `name` under the target's temporary directory.
pub fn scratch(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap_or_else(|e| panic!("cannot create {}: {e}", d.display()));
    d
}

/// The path of an executable on `PATH`.
pub fn which(name: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|d| d.join(name))
        .find(|p| p.is_file())
}

/// The tool, or `None` after printing why the test is skipped; in CI a missing tool fails.
pub fn require(names: &[&str], package: &str) -> Option<PathBuf> {
    if let Some(p) = names.iter().find_map(|n| which(n)) {
        return Some(p);
    }
    let msg = format!(
        "{} is not installed (Debian: apt-get install -y {package})",
        names.join(" / ")
    );
    if std::env::var("CI").is_ok_and(|v| v == "true") {
        panic!("{msg}; .ci/run must install it");
    }
    eprintln!("SKIP: {msg}");
    None
}

/// The JSON a measuring script wrote into `<pre id="quatlab-probe">`, from the DOM that
/// chromium's `--dump-dom` printed (its entities decoded), if the script ran.
pub fn probe_json(dom: &str) -> Option<String> {
    dom.split_once("<pre id=\"quatlab-probe\">")
        .and_then(|(_, rest)| rest.split_once("</pre>"))
        .map(|(j, _)| {
            j.replace("&lt;", "<")
                .replace("&gt;", ">")
                .replace("&quot;", "\"")
                .replace("&amp;", "&")
        })
}
