//! `quatlab lsp` over JSON-RPC: the built binary driven through its standard input and output
//! (initialize, diagnostics, hover, quick fixes, changes, shutdown), and the incremental check
//! compared with the full check after random edits of the lecture's files.

#[path = "lsp/client.rs"]
mod client;

use client::Client;
use quatlab::driver::FileKind;
use quatlab::lsp::diagnostics::of_trace;
use quatlab::lsp::document::{Doc, Encoding};
use quatlab::lsp::incremental::{full_check, Incremental};
use serde_json::{json, Value};

const EXE: &str = env!("CARGO_BIN_EXE_quatlab");

fn position(line: u64, character: u64) -> Value {
    json!({"line": line, "character": character})
}

/// The diagnostics that start on the 0-based `line`.
fn on_line(diags: &[Value], line: u64) -> Vec<Value> {
    diags
        .iter()
        .filter(|d| d["range"]["start"]["line"] == line)
        .cloned()
        .collect()
}

/// Applies a quick fix's edits of `uri` to `text`.
fn apply(text: &str, action: &Value, uri: &str) -> String {
    let edits: Vec<lsp_types::TextEdit> =
        serde_json::from_value(action["edit"]["changes"][uri].clone()).expect("edits");
    assert!(!edits.is_empty(), "a quick fix edits: {action}");
    quatlab::lsp::actions::apply_edits(text, &edits, Encoding::Utf16)
}

#[test]
fn a_session_diagnoses_hovers_fixes_and_shuts_down() {
    let mut c = Client::start(EXE);
    let caps = c.initialize(&[]);
    assert_eq!(caps["capabilities"]["positionEncoding"], "utf-16");
    assert_eq!(caps["capabilities"]["textDocumentSync"]["change"], 1);
    assert_eq!(caps["capabilities"]["hoverProvider"], true);
    assert_eq!(caps["capabilities"]["codeActionProvider"], true);

    let uri = "file:///work/lecture.proof";
    let text = "scalar a\nquaternion p, q\nlet r = (1/2, 1/2, 1/2, 1/2)\nclaim p q = q p\nclaim cos(60°) + a = a + 1/2\nshow matrix(r)\n";
    c.open(uri, 1, text);
    let diags = c.diagnostics(uri, 1);
    // The false step `p q = q p` (line 4) is an Error at the step, with its witness and hint.
    let d = on_line(&diags, 3);
    assert_eq!(d.len(), 1, "{diags:?}");
    let d = &d[0];
    assert_eq!(d["severity"], 1);
    assert_eq!(d["code"], "refuted");
    assert_eq!(d["range"]["start"]["character"], 6);
    assert_eq!(d["range"]["end"]["character"], 15);
    let msg = d["message"].as_str().unwrap();
    assert!(msg.starts_with("refuted: the two sides differ"), "{msg}");
    assert!(msg.contains("witness: p_x = "), "{msg}");
    assert!(
        msg.contains("hint: the factors of a product in the other order"),
        "{msg}"
    );
    // The true step and the `show` give nothing.
    assert_eq!(diags.len(), 1, "{diags:?}");

    // Hover on the sub-expression `cos(60°)` of line 5: its exact value, f64 and kind.
    let h = c.request(
        "textDocument/hover",
        json!({"textDocument": {"uri": uri}, "position": position(4, 8)}),
    );
    let v = h["result"]["contents"]["value"].as_str().unwrap();
    assert!(v.starts_with("**scalar** `cos(60°)`"), "{v}");
    assert!(v.contains("exact:\n```text\n1/2\n```"), "{v}");
    assert!(v.contains("f64:\n```text\n0.5\n```"), "{v}");
    assert_eq!(h["result"]["range"]["start"], position(4, 6));
    assert_eq!(h["result"]["range"]["end"], position(4, 14));
    // A declared symbol stays a symbol; a `let` is its value.
    let h = c.request(
        "textDocument/hover",
        json!({"textDocument": {"uri": uri}, "position": position(4, 17)}),
    );
    let v = h["result"]["contents"]["value"].as_str().unwrap();
    assert!(v.contains("exact:\n```text\na\n```"), "{v}");
    // A matrix is shown as a matrix, row by row.
    let h = c.request(
        "textDocument/hover",
        json!({"textDocument": {"uri": uri}, "position": position(5, 7)}),
    );
    let v = h["result"]["contents"]["value"].as_str().unwrap();
    assert!(v.starts_with("**3×3 matrix** `matrix(r)`"), "{v}");
    assert!(v.contains("[ 0  0  1 ]\n[ 1  0  0 ]\n[ 0  1  0 ]"), "{v}");

    // The quick fix on the diagnostic makes it disappear.
    let a = c.request(
        "textDocument/codeAction",
        json!({"textDocument": {"uri": uri}, "range": d["range"], "context": {"diagnostics": [d]}}),
    );
    let actions = a["result"].as_array().unwrap().clone();
    assert!(!actions.is_empty(), "{a}");
    assert_eq!(actions[0]["kind"], "quickfix");
    assert_eq!(actions[0]["diagnostics"][0]["range"], d["range"]);
    let fixed = apply(text, &actions[0], uri);
    assert_ne!(fixed, text);
    c.change(uri, 2, &fixed);
    let diags = c.diagnostics(uri, 2);
    assert!(on_line(&diags, 3).is_empty(), "{fixed}\n{diags:?}");
    assert!(diags.is_empty(), "{diags:?}");

    // A change that breaks another line.
    let broken = fixed.replace("a + 1/2", "a + 1/3");
    c.change(uri, 3, &broken);
    let diags = c.diagnostics(uri, 3);
    assert_eq!(diags.len(), 1, "{diags:?}");
    assert_eq!(diags[0]["range"]["start"]["line"], 4);
    assert!(diags[0]["message"]
        .as_str()
        .unwrap()
        .contains("witness: a = "));

    let status = c.shutdown();
    assert!(status.success(), "{status:?}");
}

#[test]
fn every_hint_is_a_quick_fix_that_makes_the_step_hold() {
    let mut c = Client::start(EXE);
    c.initialize(&[]);
    let uri = "file:///work/conj.proof";
    // A one-line claim and a chain step checked against the line above it.
    let text = "quaternion p, q\nclaim (p q)* = p* q*\nclaim (p q)*\n  = p* q*\n";
    c.open(uri, 1, text);
    let diags = c.diagnostics(uri, 1);
    assert_eq!(diags.len(), 2, "{diags:?}");
    let chain = &on_line(&diags, 3)[0];
    assert_eq!(
        chain["relatedInformation"][0]["location"]["range"]["start"]["line"],
        2
    );
    let mut version = 1;
    for d in &diags {
        let a = c.request(
            "textDocument/codeAction",
            json!({"textDocument": {"uri": uri}, "range": d["range"], "context": {"diagnostics": [d]}}),
        );
        let actions = a["result"].as_array().unwrap().clone();
        // Both hints of each step: the right side in the other order, and the left side.
        assert_eq!(actions.len(), 2, "{a}");
        for action in &actions {
            let fixed = apply(text, action, uri);
            version += 1;
            c.change(uri, version, &fixed);
            let after = c.diagnostics(uri, version);
            let line = d["range"]["start"]["line"].as_u64().unwrap();
            assert!(
                on_line(&after, line).is_empty(),
                "{}\n{fixed}\n{after:?}",
                action["title"]
            );
        }
    }
    assert!(c.shutdown().success());
}

#[test]
fn a_literate_document_is_diagnosed_at_its_own_lines() {
    let mut c = Client::start(EXE);
    c.initialize(&[]);
    let uri = "file:///work/notes.md";
    let text = "# Notes\n\nSome prose about $p q$.\n\n```quatlab\nquaternion p, q\nclaim p q = q p\n```\n\nMore prose.\n\n> ```quatlab\n> claim p q q = p q q\n> claim p* = q\n> ```\n";
    c.open(uri, 1, text);
    let diags = c.diagnostics(uri, 1);
    assert_eq!(diags.len(), 2, "{diags:?}");
    assert_eq!(diags[0]["range"]["start"], position(6, 6));
    assert_eq!(diags[0]["range"]["end"], position(6, 15));
    assert_eq!(diags[1]["range"]["start"], position(13, 8));
    let h = c.request(
        "textDocument/hover",
        json!({"textDocument": {"uri": uri}, "position": position(13, 9)}),
    );
    let v = h["result"]["contents"]["value"].as_str().unwrap();
    assert!(v.starts_with("**quaternion** `p*`"), "{v}");
    assert!(c.shutdown().success());
}

#[test]
fn syntax_errors_sit_at_their_column_in_utf16_and_in_utf8() {
    let text = "angle θ\nscalar a\nclaim θ² + ) = 1\n";
    for (offered, expect) in [(vec![], 11), (vec!["utf-8", "utf-16"], 13)] {
        let mut c = Client::start(EXE);
        let caps = c.initialize(&offered);
        let uri = "file:///work/syntax.proof";
        c.open(uri, 1, text);
        let diags = c.diagnostics(uri, 1);
        let d: Vec<&Value> = diags.iter().filter(|d| d["code"] == "syntax").collect();
        assert_eq!(d.len(), 1, "{diags:?}");
        assert_eq!(d[0]["range"]["start"], position(2, expect), "{caps}");
        assert_eq!(d[0]["range"]["end"], position(2, expect + 1));
        assert!(d[0]["message"].as_str().unwrap().contains("found `)`"));
        assert!(c.shutdown().success());
    }
}

#[test]
fn garbage_gives_diagnostics_never_a_crash() {
    let mut c = Client::start(EXE);
    c.initialize(&[]);
    // A frame that is not JSON, a request the server does not know, parameters of the wrong
    // shape: the server answers what it can and carries on.
    c.send_raw(b"{this is not json");
    let r = c.request("workspace/symbol", json!({"query": "x"}));
    assert!(r.get("error").is_some(), "{r}");
    let r = c.request("textDocument/hover", json!({"nonsense": 1}));
    assert!(r.get("error").is_some(), "{r}");
    // Documents of garbage: control characters, stray brackets, long lines, half a block.
    let mut seed = 0x2545F4914F6CDD1Du64;
    let alphabet: Vec<char> =
        "\u{0}\u{7}\t\r\n ()[]{}|‖*^²³⁻¹θφ√°π=≠<>~,;:\"'`#claimletassumeshowfigurewith0123456789.+-/·×𝑥é"
            .chars()
            .collect();
    for (i, name) in ["g.proof", "g.md", "h.proof", "h.md"].iter().enumerate() {
        let mut text = String::new();
        if name.ends_with(".md") {
            text.push_str("```quatlab\n");
        }
        for _ in 0..600 {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            text.push(alphabet[(seed % alphabet.len() as u64) as usize]);
        }
        let uri = format!("file:///work/{name}");
        c.open(&uri, i as i64, &text);
        let _ = c.diagnostics(&uri, i as i64);
        let h = c.request(
            "textDocument/hover",
            json!({"textDocument": {"uri": uri}, "position": position(0, 3)}),
        );
        assert!(h.get("error").is_none(), "{h}");
    }
    assert!(c.shutdown().success());
}

#[test]
fn a_newer_change_supersedes_older_ones() {
    let mut c = Client::start(EXE);
    c.initialize(&[]);
    let uri = "file:///work/keyframes.md";
    let text = std::fs::read_to_string("proofs/03-keyframes.md").unwrap();
    c.open(uri, 1, &text);
    for v in 2..=6 {
        c.change(
            uri,
            v,
            &text.replacen("quatlab", "quatlab ", (v % 2) as usize),
        );
    }
    let last = c.diagnostics(uri, 6);
    let _ = c.request(
        "textDocument/hover",
        json!({"textDocument": {"uri": uri}, "position": position(0, 0)}),
    );
    // Nothing older is published after the newest version.
    let versions: Vec<i64> = c
        .notifications
        .iter()
        .filter(|m| m["method"] == "textDocument/publishDiagnostics")
        .filter_map(|m| m["params"]["version"].as_i64())
        .collect();
    assert!(versions.iter().all(|v| *v >= 6), "{versions:?}");
    let full = full_diagnostics(uri, &text.replacen("quatlab", "quatlab ", 0));
    assert_eq!(last.len(), full.len());
    assert!(c.shutdown().success());
}

#[test]
fn exit_without_shutdown_is_status_1() {
    let mut c = Client::start(EXE);
    c.initialize(&[]);
    c.notify("exit", json!(null));
    let status = c.hang_up();
    assert_eq!(status.code(), Some(1));
}

/// The diagnostics of a full check of `text`, as JSON.
fn full_diagnostics(uri: &str, text: &str) -> Vec<Value> {
    let u: lsp_types::Uri = uri.parse().unwrap();
    let path = uri.strip_prefix("file://").unwrap();
    let kind = FileKind::of(std::path::Path::new(path));
    let doc = Doc::new(path, text, kind);
    let p = of_trace(&full_check(&doc), &doc, &u, Encoding::Utf16);
    p.diagnostics
        .iter()
        .map(|d| serde_json::to_value(d).unwrap())
        .collect()
}

/// The diagnostics and quick fixes of the incremental check, as JSON.
fn incremental_diagnostics(inc: &mut Incremental, uri: &str, text: &str) -> (Vec<Value>, Value) {
    let u: lsp_types::Uri = uri.parse().unwrap();
    let path = uri.strip_prefix("file://").unwrap();
    let kind = FileKind::of(std::path::Path::new(path));
    let doc = Doc::new(path, text, kind);
    let t = inc.check(&doc, &|| false).expect("not cancelled");
    let p = of_trace(&t, &doc, &u, Encoding::Utf16);
    let ds = p
        .diagnostics
        .iter()
        .map(|d| serde_json::to_value(d).unwrap())
        .collect();
    (ds, serde_json::to_value(&p.actions).unwrap())
}

#[test]
fn an_edit_inside_a_claim_rechecks_that_claim_alone() {
    let text =
        "scalar a, b\nlet c = a + b\nclaim c = a + b\nclaim c c = c²\nclaim 2 c = c + a + b\n";
    let uri = "file:///work/inc.proof";
    let mut inc = Incremental::default();
    incremental_diagnostics(&mut inc, uri, text);
    // The scene and three claims.
    assert_eq!((inc.last_checked, inc.last_units), (4, 4));
    let (d, _) = incremental_diagnostics(&mut inc, uri, &text.replace("c c = c²", "c c = c³"));
    assert_eq!(inc.last_checked, 1);
    assert_eq!(d.len(), 1);
    assert_eq!(
        d,
        full_diagnostics(uri, &text.replace("c c = c²", "c c = c³"))
    );
    // An edit of the `let` changes what every claim below it says.
    incremental_diagnostics(
        &mut inc,
        uri,
        &text.replace("a + b\nclaim c =", "a - b\nclaim c ="),
    );
    assert_eq!(inc.last_checked, 4);
}

/// A small deterministic generator for the random edits.
struct Rng(u64);

impl Rng {
    fn next(&mut self, n: usize) -> usize {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 % n.max(1) as u64) as usize
    }
}

/// One random edit of a line: a relation or a number changed, a line deleted, duplicated or
/// swapped with the next, a character typed; a blank line or a comment line inserted, a blank
/// line deleted (each above the statements below it, which then sit at other lines).
fn random_edit(text: &str, rng: &mut Rng) -> String {
    let mut lines: Vec<String> = text.split('\n').map(String::from).collect();
    let n = lines.len();
    let i = rng.next(n);
    match rng.next(9) {
        6 => lines.insert(i, String::new()),
        7 => lines.insert(i, "# a comment".to_string()),
        8 => {
            if let Some(j) = (i..n).find(|&j| lines[j].trim().is_empty()) {
                lines.remove(j);
            }
        }
        0 => {
            lines.remove(i);
        }
        1 => {
            let l = lines[i].clone();
            lines.insert(i, l);
        }
        2 if i + 1 < n => lines.swap(i, i + 1),
        3 => lines[i] = lines[i].replacen('=', "≠", 1),
        4 => lines[i] = lines[i].replacen('2', "3", 1),
        _ => {
            let l = &mut lines[i];
            let at = l
                .char_indices()
                .map(|(j, _)| j)
                .nth(rng.next(l.chars().count() + 1));
            let c = ['a', ')', ' ', 'q', '*', '1', '/'][rng.next(7)];
            l.insert(at.unwrap_or(l.len()), c);
        }
    }
    lines.join("\n")
}

#[test]
fn the_incremental_check_agrees_with_the_full_check_after_random_edits() {
    let mut files: Vec<_> = std::fs::read_dir("proofs")
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    let mut rng = Rng(0x9E3779B97F4A7C15);
    let mut compared = 0;
    let mut moved = 0;
    for f in &files {
        let mut text = std::fs::read_to_string(f).unwrap();
        let uri = format!("file:///work/{}", f.display());
        let mut inc = Incremental::default();
        for _ in 0..5 {
            let (d, _) = incremental_diagnostics(&mut inc, &uri, &text);
            moved += inc.last_moved;
            let full = full_diagnostics(&uri, &text);
            assert_eq!(
                d,
                full,
                "{}: the incremental check differs on\n{text}",
                f.display()
            );
            compared += 1;
            text = random_edit(&text, &mut rng);
        }
    }
    assert!(compared >= 50);
    // The edits moved statements, and their cached results were moved with them.
    assert!(moved > 0);
}

/// `text` with `line` inserted above its first statement: at the top of a proof file, after
/// the opening of a literate document's first `quatlab` block.
fn insert_at_top(text: &str, line: &str) -> String {
    match text.find("```quatlab\n") {
        Some(i) => {
            let at = i + "```quatlab\n".len();
            format!("{}{line}\n{}", &text[..at], &text[at..])
        }
        None => format!("{line}\n{text}"),
    }
}

#[test]
fn a_blank_or_comment_line_inserted_at_the_top_rechecks_nothing() {
    // The lecture, and files whose messages name other lines (`the assumption of line 12`,
    // `the substitution on line 6`, `defined on line 3`).
    let mut files: Vec<std::path::PathBuf> = std::fs::read_dir("proofs")
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    for f in [
        "err/assume-second-substitution.proof",
        "err/functions-errors.proof",
        "err/order-contradictory-assumptions.proof",
        "err/type-error-with.proof",
        "err/unreadable-assumption.proof",
        "err/order-review-contradictions.proof",
        "sound/range-with.proof",
        "sound/angnum-contradiction.proof",
    ] {
        files.push(std::path::Path::new("tests/data").join(f));
    }
    let mut named_lines = 0;
    for f in &files {
        let original = std::fs::read_to_string(f).unwrap();
        let uri = format!("file:///work/{}", f.display());
        let mut inc = Incremental::default();
        let (before, _) = incremental_diagnostics(&mut inc, &uri, &original);
        let mut text = original.clone();
        for line in ["", "# a comment", "", "   "] {
            text = insert_at_top(&text, line);
            let (d, _) = incremental_diagnostics(&mut inc, &uri, &text);
            assert_eq!(
                (inc.last_checked, inc.last_moved),
                (0, inc.last_units),
                "{}: inserting {line:?} checked statements again",
                f.display()
            );
            assert_eq!(d, full_diagnostics(&uri, &text), "{}", f.display());
            assert_eq!(d.len(), before.len());
        }
        // And back: the lines deleted again, every result in its first place.
        let (d, _) = incremental_diagnostics(&mut inc, &uri, &original);
        assert_eq!((inc.last_checked, inc.last_moved), (0, inc.last_units));
        assert_eq!(d, before, "{}", f.display());
        named_lines += before
            .iter()
            .filter(|d| d["message"].as_str().unwrap_or("").contains(" line "))
            .count();
    }
    // Messages that name lines were among those moved.
    assert!(named_lines > 0);
}

#[test]
fn a_line_inserted_between_a_let_and_its_claims_moves_the_claims_alone() {
    let text =
        "scalar a, b\nlet c = a + b\nclaim c = a + b\nclaim c c = c³\nclaim 2 c = c + a + b\n";
    let uri = "file:///work/move.proof";
    let mut inc = Incremental::default();
    incremental_diagnostics(&mut inc, uri, text);
    let moved = text.replace("claim c c", "\n# c squared\nclaim c c");
    let (d, _) = incremental_diagnostics(&mut inc, uri, &moved);
    // The scene and the first claim stay where they were; the two claims below are moved.
    assert_eq!((inc.last_checked, inc.last_moved), (0, 2));
    assert_eq!(d.len(), 1);
    assert_eq!(d[0]["range"]["start"]["line"], 5);
    assert_eq!(d, full_diagnostics(uri, &moved));
}
