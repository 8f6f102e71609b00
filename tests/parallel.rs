//! `check_paths` checks files in parallel; its traces must be those of checking the files one
//! by one, in the sorted order, and the exit status that of the worst file.

use quatlab::check::exit_code;
use quatlab::driver::{check_path, check_paths};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn sorted_proofs(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|rd| rd.flatten().map(|e| e.path()).collect())
        .unwrap_or_default();
    // Proof files and literate documents (every `.md` in these folders has a quatlab block).
    files.retain(|p| p.extension().is_some_and(|x| x == "proof" || x == "md"));
    files.sort();
    files
}

#[test]
fn parallel_traces_are_the_sequential_ones_in_order() {
    // The traces are compared exactly, so what stops a runaway statement must not depend on
    // the clock: on a loaded machine the 10 s time limit may come before the memory limit in
    // one run and not in the other. The default time limit (of every thread, rayon's too) is
    // raised; the memory and work limits are deterministic.
    quatlab::budget::set_default_limits(quatlab::budget::Limits {
        max_time: std::time::Duration::from_secs(300),
        ..quatlab::budget::limits()
    });
    let dirs = [
        root().join("tests/data/ok"),
        root().join("proofs"),
        root().join("tests/data/err"),
    ];
    let single = root().join("tests/data/ok/not-equal.proof");
    let mut args: Vec<PathBuf> = dirs.to_vec();
    args.insert(1, single.clone());
    let got = check_paths(&args);
    let mut want = Vec::new();
    for (i, d) in dirs.iter().enumerate() {
        if i == 1 {
            want.push(check_path(&single));
        }
        want.extend(sorted_proofs(d).iter().map(|f| check_path(f)));
    }
    assert_eq!(got.len(), want.len());
    for (g, w) in got.iter().zip(&want) {
        // Compared as printed: a side whose f64 value is `NaN` is never `==` itself.
        assert_eq!(format!("{g:?}"), format!("{w:?}"), "{}", w.path);
    }
    // tests/data/err holds a file with a syntax error: the worst status, 2, wins.
    assert_eq!(exit_code(&got), 2);
    // Only good files and the lecture (whose errata are expected): 0.
    assert_eq!(exit_code(&check_paths(&dirs[..2])), 0);
}

#[test]
fn an_empty_directory_keeps_its_place() {
    let empty = std::env::temp_dir().join(format!("quatlab-empty-{}", std::process::id()));
    std::fs::create_dir_all(&empty).expect("a temporary directory");
    let ok = root().join("tests/data/ok/not-equal.proof");
    let got = check_paths(&[ok.clone(), empty.clone(), ok]);
    let _ = std::fs::remove_dir(&empty);
    assert_eq!(got.len(), 3);
    assert!(got[0].unreadable.is_none() && got[2].unreadable.is_none());
    assert_eq!(
        got[1].unreadable.as_deref(),
        Some("the directory holds no *.proof files")
    );
    assert_eq!(exit_code(&got), 2);
}
