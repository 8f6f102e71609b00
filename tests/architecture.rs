//! The dependency direction of `src/`, read from the source text.
//!
//! Every `src/**/*.rs` file of the library (the binary's `src/main.rs` is a crate of its own)
//! is one node of a graph. Its edges are the paths it names: `crate::…`, `super::…` and
//! `self::…` paths anywhere in its code (comments and string literals aside), the items of
//! grouped `use a::{b, c::{d, e}}` trees, and `use child::…` of a module's own children. A
//! `#[cfg(test)]` module is skipped whole: unit tests may use whatever they test with. Each
//! path resolves to the file of the longest module prefix it names. A module file (`mod.rs`,
//! `lib.rs`, or `a.rs` beside an `a/` directory) owns its subtree: its edges into its own
//! descendants (declarations and re-exports) are not dependencies between peers, and are left
//! out.
//!
//! The strongly connected components of that graph (Tarjan's algorithm) with more than one
//! file are the import cycles. The test asserts that they are exactly the ones in
//! [`ALLOWED_CYCLES`], so a new cycle fails it, and so does an allowed one that is gone or
//! has changed: the list can only shrink.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The import cycles that remain, each the exact set of files of one strongly connected
/// component, with what must be done to remove it. There are none: a new cycle fails the
/// test, and an entry here would have to name the files of a cycle that exists.
const ALLOWED_CYCLES: &[(&[&str], &str)] = &[];

/// Layers that must not name others: `(files under this prefix, a module path from `crate::`
/// they must not name, why)`. Each row is an "Architecture invariant" of `ARCHITECTURE.md`.
const FORBIDDEN: &[(&str, &str, &str)] = &[
    // The engine below the language.
    (
        "src/exact",
        "lang",
        "the exact engine knows nothing of the language",
    ),
    (
        "src/exact",
        "check",
        "the exact engine knows nothing of checking",
    ),
    (
        "src/exact",
        "order",
        "the exact engine knows nothing of certificates",
    ),
    (
        "src/exact",
        "geom",
        "the exact engine is a scalar, below geometry",
    ),
    (
        "src/order",
        "lang",
        "certificates know nothing of the language",
    ),
    (
        "src/order",
        "check",
        "certificates know nothing of checking",
    ),
    (
        "src/geom",
        "exact",
        "geometry is written over `Scalar` alone",
    ),
    ("src/geom", "lang", "geometry knows nothing of the language"),
    // The language below the checker.
    (
        "src/lang",
        "check",
        "the language knows nothing of checking",
    ),
    ("src/lang", "driver", "the language knows nothing of files"),
    (
        "src/lang",
        "literate",
        "the language knows nothing of documents",
    ),
    (
        "src/lang",
        "render",
        "the language knows nothing of reports",
    ),
    ("src/lang", "doc", "the language knows nothing of handouts"),
    // The readers and the checker below the driver.
    (
        "src/literate.rs",
        "check",
        "the Markdown reader reads; the driver checks",
    ),
    (
        "src/literate.rs",
        "driver",
        "the Markdown reader reads; the driver checks",
    ),
    (
        "src/literate.rs",
        "render",
        "the Markdown reader knows nothing of the writers",
    ),
    (
        "src/literate.rs",
        "doc::layout",
        "the Markdown reader writes prose in the document model; the layout makes handouts",
    ),
    (
        "src/literate.rs",
        "doc::sheet",
        "the Markdown reader writes prose in the document model; the layout makes handouts",
    ),
    (
        "src/literate.rs",
        "handout",
        "the Markdown reader knows nothing of handouts",
    ),
    (
        "src/check",
        "driver",
        "the checker checks text; the driver finds and reads files",
    ),
    (
        "src/check",
        "render",
        "traces are data; the renderers read them",
    ),
    ("src/check", "doc", "traces are data; the layout reads them"),
    (
        "src/check",
        "handout",
        "traces are data; handouts read them",
    ),
    // The audit beside the decision.
    (
        "src/audit",
        "exact",
        "the audit shares no code with the decision",
    ),
    (
        "src/audit",
        "order",
        "the audit shares no code with the decision",
    ),
    (
        "src/audit",
        "geom",
        "the audit shares no code with the decision",
    ),
    ("src/audit", "lang::eval", "the audit has its own evaluator"),
    (
        "src/audit",
        "lang::domain",
        "the audit has its own evaluator",
    ),
    // Data and layout above the checker, writers at the top.
    ("src/figure", "check", "figures are data"),
    (
        "src/figure",
        "render",
        "figures are data; the writers draw them",
    ),
    (
        "src/doc",
        "render",
        "the document tree is typeset once; the writers only write it out",
    ),
    (
        "src/doc",
        "driver",
        "the layout reads traces and checks nothing",
    ),
    (
        "src/render",
        "exact",
        "renderers read traces and compute nothing",
    ),
    (
        "src/render",
        "order",
        "renderers read traces and compute nothing",
    ),
    (
        "src/render",
        "driver",
        "renderers read traces and check nothing",
    ),
    // The language server is a client of the driver and the checker, as the renderers are.
    ("src/check", "lsp", "the checker knows nothing of editors"),
    ("src/lang", "lsp", "the language knows nothing of editors"),
    (
        "src/driver.rs",
        "lsp",
        "the driver knows nothing of editors",
    ),
    ("src/render", "lsp", "the renderers know nothing of editors"),
    (
        "src/lsp",
        "render",
        "the server reads traces beside the renderers, not through them",
    ),
];

/// One library source file.
struct Source {
    /// `src/…`, with forward slashes.
    file: String,
    /// Its module path below the crate root (`["check", "trace"]`).
    module: Vec<String>,
    /// Whether it owns a subtree (`mod.rs`, `lib.rs`, or `a.rs` beside `a/`).
    owns_subtree: bool,
    text: String,
}

/// The `.rs` files under `dir`, in sorted order.
fn rust_files(dir: &Path) -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
            .unwrap_or_else(|e| panic!("cannot read {}: {e}", dir.display()))
            .map(|e| e.expect("a directory entry").path())
            .collect();
        entries.sort();
        for p in entries {
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|x| x == "rs") {
                out.push(p);
            }
        }
    }
    let mut files = Vec::new();
    walk(dir, &mut files);
    files
}

fn sources() -> Vec<Source> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let src = root.join("src");
    let mut out = Vec::new();
    for p in rust_files(&src) {
        let rel = p.strip_prefix(&src).expect("under src");
        let parts: Vec<String> = rel
            .iter()
            .map(|c| c.to_string_lossy().into_owned())
            .collect();
        let file = format!("src/{}", parts.join("/"));
        if file == "src/main.rs" || file.starts_with("src/bin/") {
            continue;
        }
        let mut module: Vec<String> = parts.clone();
        let last = module.pop().expect("a file name");
        let stem = last.trim_end_matches(".rs").to_string();
        let owns_subtree = if stem == "mod" || (module.is_empty() && stem == "lib") {
            true
        } else {
            module.push(stem);
            p.with_extension("").is_dir()
        };
        let text = std::fs::read_to_string(&p)
            .unwrap_or_else(|e| panic!("cannot read {}: {e}", p.display()));
        out.push(Source {
            file,
            module,
            owns_subtree,
            text,
        });
    }
    out
}

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Ident(String),
    Path, // `::`
    Open,
    Close,
    Comma,
    Semi,
    Star,
    Dot,
    Other,
}

/// The tokens of Rust source that matter here; comments, string and character literals and
/// lifetimes are skipped.
fn tokens(src: &str) -> Vec<Tok> {
    let c: Vec<char> = src.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    let at = |k: usize| c.get(k).copied().unwrap_or('\0');
    while i < c.len() {
        let ch = c[i];
        if ch == '/' && at(i + 1) == '/' {
            while i < c.len() && c[i] != '\n' {
                i += 1;
            }
        } else if ch == '/' && at(i + 1) == '*' {
            let mut depth = 0;
            while i < c.len() {
                if c[i] == '/' && at(i + 1) == '*' {
                    depth += 1;
                    i += 2;
                } else if c[i] == '*' && at(i + 1) == '/' {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
        } else if ch == '"' {
            i += 1;
            while i < c.len() && c[i] != '"' {
                i += if c[i] == '\\' { 2 } else { 1 };
            }
            i += 1;
        } else if (ch == 'r' || (ch == 'b' && at(i + 1) == 'r'))
            && matches!(at(i + 1 + usize::from(ch == 'b')), '#' | '"')
            && !(i > 0 && (c[i - 1].is_alphanumeric() || c[i - 1] == '_'))
        {
            // A raw string `r#"…"#` (or a raw identifier `r#name`, which is read as a name).
            let mut k = i + 1 + usize::from(ch == 'b');
            let mut hashes = 0;
            while at(k) == '#' {
                hashes += 1;
                k += 1;
            }
            if at(k) != '"' {
                i = k; // `r#ident`
                continue;
            }
            k += 1;
            loop {
                if k >= c.len() {
                    break;
                }
                if c[k] == '"' && (1..=hashes).all(|h| at(k + h) == '#') {
                    k += 1 + hashes;
                    break;
                }
                k += 1;
            }
            i = k;
        } else if ch == '\'' {
            if at(i + 1) == '\\' {
                // An escaped character literal.
                i += 2;
                while i < c.len() && c[i] != '\'' {
                    i += 1;
                }
                i += 1;
            } else if at(i + 2) == '\'' {
                i += 3; // a character literal
            } else {
                i += 1; // a lifetime
            }
        } else if ch.is_alphabetic() || ch == '_' {
            let start = i;
            while i < c.len() && (c[i].is_alphanumeric() || c[i] == '_') {
                i += 1;
            }
            out.push(Tok::Ident(c[start..i].iter().collect()));
        } else if ch.is_ascii_digit() {
            while i < c.len() && (c[i].is_alphanumeric() || c[i] == '_') {
                i += 1;
            }
            out.push(Tok::Other);
        } else {
            i += 1;
            out.push(match ch {
                ':' if at(i) == ':' => {
                    i += 1;
                    Tok::Path
                }
                '{' => Tok::Open,
                '}' => Tok::Close,
                ',' => Tok::Comma,
                ';' => Tok::Semi,
                '*' => Tok::Star,
                '.' => Tok::Dot,
                c if c.is_whitespace() => continue,
                _ => Tok::Other,
            });
        }
    }
    out
}

/// Reads a path or use tree at `toks[*i]` whose segments so far are `prefix`, pushing every
/// leaf path (a glob leaves its prefix).
fn tree(toks: &[Tok], i: &mut usize, prefix: Vec<String>, out: &mut Vec<Vec<String>>) {
    let mut path = prefix;
    loop {
        match toks.get(*i) {
            Some(Tok::Ident(s)) => {
                if s == "self" && !path.is_empty() {
                    // `use a::{self, b}`: `self` is the prefix itself.
                } else {
                    path.push(s.clone());
                }
                *i += 1;
                if toks.get(*i) == Some(&Tok::Path) {
                    *i += 1;
                    continue;
                }
                out.push(path);
                return;
            }
            Some(Tok::Star) => {
                *i += 1;
                out.push(path);
                return;
            }
            Some(Tok::Open) => {
                *i += 1;
                loop {
                    match toks.get(*i) {
                        Some(Tok::Close) => {
                            *i += 1;
                            return;
                        }
                        Some(Tok::Comma) => *i += 1,
                        None => return,
                        _ => {
                            let before = *i;
                            tree(toks, i, path.clone(), out);
                            if *i == before {
                                *i += 1;
                            }
                        }
                    }
                }
            }
            _ => {
                out.push(path);
                return;
            }
        }
    }
}

/// The absolute module paths (from the crate root) that `s` names.
fn named_paths(s: &Source, children: &BTreeSet<Vec<String>>) -> Vec<Vec<String>> {
    let toks = tokens(&s.text);
    let mut out = Vec::new();
    // The inline modules (`mod tests { … }`) we are in, with the brace depth each opened at.
    let mut inline: Vec<(String, usize)> = Vec::new();
    let mut depth = 0usize;
    let mut in_use = false;
    let mut i = 0;
    while i < toks.len() {
        let here = || {
            let mut m = s.module.clone();
            m.extend(inline.iter().map(|(n, _)| n.clone()));
            m
        };
        match &toks[i] {
            Tok::Open => {
                depth += 1;
                i += 1;
            }
            Tok::Close => {
                depth = depth.saturating_sub(1);
                if inline.last().is_some_and(|(_, d)| *d == depth) {
                    inline.pop();
                }
                i += 1;
            }
            Tok::Semi => {
                in_use = false;
                i += 1;
            }
            Tok::Ident(kw) if kw == "mod" => {
                if let (Some(Tok::Ident(name)), Some(Tok::Open)) =
                    (toks.get(i + 1), toks.get(i + 2))
                {
                    // A test module (`#[cfg(test)] mod tests { … }`) is not part of the
                    // library: its imports are the tests' own, so it is skipped whole.
                    let cfg_test = toks.get(i.saturating_sub(6)..i).is_some_and(|w| {
                        w.windows(4).any(|p| {
                            matches!(p, [Tok::Ident(c), Tok::Other, Tok::Ident(t), Tok::Other]
                                if c == "cfg" && t == "test")
                        })
                    });
                    if cfg_test {
                        let mut level = 0usize;
                        i += 2;
                        while let Some(t) = toks.get(i) {
                            match t {
                                Tok::Open => level += 1,
                                Tok::Close => {
                                    level = level.saturating_sub(1);
                                    if level == 0 {
                                        i += 1;
                                        break;
                                    }
                                }
                                _ => {}
                            }
                            i += 1;
                        }
                        continue;
                    }
                    inline.push((name.clone(), depth));
                    depth += 1;
                    i += 3;
                } else {
                    i += 1;
                }
            }
            Tok::Ident(kw) if kw == "use" => {
                in_use = true;
                i += 1;
                // `use child::…` (a module's own child, without `self::`).
                if let (Some(Tok::Ident(first)), Some(Tok::Path)) = (toks.get(i), toks.get(i + 1)) {
                    let mut child = here();
                    child.push(first.clone());
                    if !["crate", "super", "self"].contains(&first.as_str())
                        && children.contains(&child)
                    {
                        let mut paths = Vec::new();
                        tree(&toks, &mut i, here(), &mut paths);
                        out.extend(paths);
                    }
                }
            }
            Tok::Ident(kw)
                if ["crate", "super", "self"].contains(&kw.as_str())
                    && toks.get(i + 1) == Some(&Tok::Path)
                    && !(kw == "self" && !in_use && i > 0 && toks[i - 1] == Tok::Path) =>
            {
                // Resolve the leading `crate`/`super`/`self` segments, then read the rest.
                let mut base = here();
                let mut k = i;
                let mut first = true;
                loop {
                    match toks.get(k) {
                        Some(Tok::Ident(w)) if w == "crate" && first => base.clear(),
                        Some(Tok::Ident(w)) if w == "self" && first => {}
                        Some(Tok::Ident(w)) if w == "super" => {
                            base.pop();
                        }
                        _ => break,
                    }
                    first = false;
                    if toks.get(k + 1) != Some(&Tok::Path) {
                        break;
                    }
                    k += 2;
                }
                let mut paths = Vec::new();
                tree(&toks, &mut k, base, &mut paths);
                out.extend(paths);
                i = k.max(i + 1);
            }
            _ => i += 1,
        }
    }
    out
}

/// The file-level graph: for each file, the files it depends on.
fn graph(srcs: &[Source]) -> BTreeMap<String, BTreeSet<String>> {
    let by_module: BTreeMap<Vec<String>, usize> = srcs
        .iter()
        .enumerate()
        .map(|(k, s)| (s.module.clone(), k))
        .collect();
    let modules: BTreeSet<Vec<String>> = by_module.keys().cloned().collect();
    let mut g = BTreeMap::new();
    for s in srcs {
        let mut children = BTreeSet::new();
        for m in &modules {
            if m.len() == s.module.len() + 1 && m.starts_with(&s.module) && s.owns_subtree {
                children.insert(m.clone());
            }
        }
        let mut deps = BTreeSet::new();
        for p in named_paths(s, &children) {
            // The file of the longest module prefix.
            let Some(target) = (0..=p.len())
                .rev()
                .find_map(|n| by_module.get(&p[..n]).map(|&k| &srcs[k]))
            else {
                continue;
            };
            if target.file == s.file {
                continue;
            }
            if s.owns_subtree
                && target.module.len() > s.module.len()
                && target.module.starts_with(&s.module)
            {
                continue;
            }
            deps.insert(target.file.clone());
        }
        g.insert(s.file.clone(), deps);
    }
    g
}

/// The strongly connected components of `g` with more than one node (Tarjan), each sorted,
/// in sorted order.
fn cycles(g: &BTreeMap<String, BTreeSet<String>>) -> Vec<Vec<String>> {
    struct Tarjan<'a> {
        g: &'a BTreeMap<String, BTreeSet<String>>,
        index: BTreeMap<&'a str, usize>,
        low: BTreeMap<&'a str, usize>,
        stack: Vec<&'a str>,
        on_stack: BTreeSet<&'a str>,
        next: usize,
        out: Vec<Vec<String>>,
    }
    impl<'a> Tarjan<'a> {
        fn visit(&mut self, v: &'a str) {
            self.index.insert(v, self.next);
            self.low.insert(v, self.next);
            self.next += 1;
            self.stack.push(v);
            self.on_stack.insert(v);
            let g = self.g;
            for w in g.get(v).into_iter().flatten() {
                let w = w.as_str();
                if !self.index.contains_key(w) {
                    self.visit(w);
                    let lw = self.low[w];
                    let lv = self.low[v];
                    self.low.insert(v, lv.min(lw));
                } else if self.on_stack.contains(w) {
                    let iw = self.index[w];
                    let lv = self.low[v];
                    self.low.insert(v, lv.min(iw));
                }
            }
            if self.low[v] == self.index[v] {
                let mut comp = Vec::new();
                while let Some(w) = self.stack.pop() {
                    self.on_stack.remove(w);
                    comp.push(w.to_string());
                    if w == v {
                        break;
                    }
                }
                if comp.len() > 1 {
                    comp.sort();
                    self.out.push(comp);
                }
            }
        }
    }
    let mut t = Tarjan {
        g,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on_stack: BTreeSet::new(),
        next: 0,
        out: Vec::new(),
    };
    for v in g.keys() {
        if !t.index.contains_key(v.as_str()) {
            t.visit(v);
        }
    }
    t.out.sort();
    t.out
}

/// The edges of `g` inside one component, to show how a cycle closes.
fn edges_within(g: &BTreeMap<String, BTreeSet<String>>, comp: &[String]) -> String {
    let mut s = String::new();
    for a in comp {
        for b in g.get(a).into_iter().flatten() {
            if comp.contains(b) {
                s.push_str(&format!("      {a} -> {b}\n"));
            }
        }
    }
    s
}

#[test]
fn the_file_imports_of_src_form_no_cycle_beyond_the_allowed_ones() {
    let g = graph(&sources());
    let found = cycles(&g);
    let allowed: Vec<Vec<String>> = ALLOWED_CYCLES
        .iter()
        .map(|(files, _)| {
            let mut v: Vec<String> = files.iter().map(|f| f.to_string()).collect();
            v.sort();
            v
        })
        .collect();
    let mut problems = String::new();
    for c in &found {
        if !allowed.contains(c) {
            problems.push_str(&format!(
                "  a cycle that is not allowed:\n    {}\n    through\n{}",
                c.join(", "),
                edges_within(&g, c)
            ));
        }
    }
    for (a, (_, why)) in allowed.iter().zip(ALLOWED_CYCLES) {
        if !found.contains(a) {
            problems.push_str(&format!(
                "  an allowed cycle is gone or has changed (remove it from ALLOWED_CYCLES, or \
                 write the component that remains): {}\n    ({why})\n",
                a.join(", ")
            ));
        }
    }
    assert!(
        problems.is_empty(),
        "the file-level imports of src/ have these cycles:\n{}\nthe problems:\n{problems}",
        found
            .iter()
            .map(|c| format!("  {}", c.join(", ")))
            .collect::<Vec<_>>()
            .join("\n")
    );
}

#[test]
fn layers_do_not_name_what_they_must_not_know() {
    let srcs = sources();
    let mut problems = Vec::new();
    for (under, forbidden, why) in FORBIDDEN {
        let forbidden: Vec<String> = forbidden.split("::").map(str::to_string).collect();
        let layer: Vec<&Source> = srcs
            .iter()
            .filter(|s| s.file == *under || s.file.starts_with(&format!("{under}/")))
            .collect();
        assert!(!layer.is_empty(), "no file under {under}");
        for s in layer {
            for p in named_paths(s, &BTreeSet::new()) {
                if p.starts_with(&forbidden) {
                    problems.push(format!("{} names crate::{} ({why})", s.file, p.join("::")));
                }
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// The reader itself: each kind of path it must see resolves, and what is no path is not read.
#[test]
fn the_reader_resolves_every_form_of_path() {
    let s = Source {
        file: "src/a/b.rs".into(),
        module: vec!["a".into(), "b".into()],
        owns_subtree: false,
        text: r##"
            use crate::x::{y, z::{self, w}, v::*};
            use super::c;
            pub(crate) use self::inner::d;
            // use crate::in_comment;
            /* crate::in_block /* nested */ crate::still */
            const S: &str = "crate::in_string \" crate::escaped";
            const R: &str = r#"crate::in_raw "# ;
            fn f<'a>(x: &'a str) -> char { let _ = crate::e::f(x); '"' }
            mod tests { use super::*; fn g() { super::super::h::i(); } }
            #[cfg(test)]
            mod unit { use crate::only_in_tests::t; fn u() { crate::nor_this(); } }
            fn after() { crate::j::k(); }
        "##
        .into(),
    };
    let got: Vec<String> = named_paths(&s, &BTreeSet::new())
        .iter()
        .map(|p| p.join("::"))
        .collect();
    assert_eq!(
        got,
        [
            "x::y",
            "x::z",
            "x::z::w",
            "x::v",
            "a::c",
            "a::b::inner::d",
            "e::f",
            "a::b",
            "a::h::i",
            "j::k"
        ]
    );
    // A module's own child, named without `self::`.
    let m = Source {
        file: "src/a/mod.rs".into(),
        module: vec!["a".into()],
        owns_subtree: true,
        text: "use b::C;\nuse std::fmt;\n".into(),
    };
    let children: BTreeSet<Vec<String>> = [vec!["a".to_string(), "b".to_string()]].into();
    let got: Vec<Vec<String>> = named_paths(&m, &children);
    assert_eq!(got, [vec!["a", "b", "C"]]);
}

/// Tarjan's components on a small graph: two cycles, a self-contained chain, and a node that
/// only points into a cycle.
#[test]
fn components_are_the_cycles() {
    let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let mut edge = |a: &str, b: &str| {
        g.entry(a.into()).or_default().insert(b.into());
        g.entry(b.into()).or_default();
    };
    edge("a", "b");
    edge("b", "c");
    edge("c", "a");
    edge("d", "a");
    edge("e", "f");
    edge("f", "g");
    edge("x", "y");
    edge("y", "x");
    assert_eq!(cycles(&g), [vec!["a", "b", "c"], vec!["x", "y"]]);
}

/// The `impl Checker` methods of `src/check/` that each file calls, as a file-level graph:
/// for each file, the files whose `impl Checker` blocks define a method it calls on the
/// checker (`self.m(…)` inside an `impl Checker` block, `ck.m(…)`, `me.m(…)` or
/// `checker.m(…)` anywhere). Test modules are left out.
fn method_graph(srcs: &[Source]) -> BTreeMap<String, BTreeSet<String>> {
    let check: Vec<&Source> = srcs
        .iter()
        .filter(|s| s.file.starts_with("src/check/"))
        .collect();
    // The library tokens of each file, with the `impl Checker` block each token is in.
    let mut toks_of: Vec<(String, Vec<(Tok, bool)>)> = Vec::new();
    for s in &check {
        let toks = tokens(&s.text);
        let mut out = Vec::new();
        let mut depth = 0usize;
        let mut impl_at: Option<usize> = None;
        let mut i = 0;
        while i < toks.len() {
            let t = &toks[i];
            // `#[cfg(test)] mod name { … }` is skipped whole.
            if let (Tok::Ident(m), Some(Tok::Ident(_)), Some(Tok::Open)) =
                (t, toks.get(i + 1), toks.get(i + 2))
            {
                let cfg_test = m == "mod"
                    && toks.get(i.saturating_sub(6)..i).is_some_and(|w| {
                        w.windows(4).any(|p| {
                            matches!(p, [Tok::Ident(c), Tok::Other, Tok::Ident(t), Tok::Other]
                                if c == "cfg" && t == "test")
                        })
                    });
                if cfg_test {
                    let mut level = 0usize;
                    i += 2;
                    while let Some(t) = toks.get(i) {
                        match t {
                            Tok::Open => level += 1,
                            Tok::Close => {
                                level = level.saturating_sub(1);
                                if level == 0 {
                                    break;
                                }
                            }
                            _ => {}
                        }
                        i += 1;
                    }
                    i += 1;
                    continue;
                }
            }
            match t {
                Tok::Ident(k) if k == "impl" && depth == 0 => {
                    let header: Vec<&Tok> =
                        toks[i..].iter().take_while(|t| **t != Tok::Open).collect();
                    let checker = header.contains(&&Tok::Ident("Checker".into()))
                        && !header.contains(&&Tok::Ident("for".into()));
                    if checker {
                        impl_at = Some(depth);
                    }
                }
                Tok::Open => depth += 1,
                Tok::Close => {
                    depth = depth.saturating_sub(1);
                    if impl_at == Some(depth) {
                        impl_at = None;
                    }
                }
                _ => {}
            }
            out.push((t.clone(), impl_at.is_some() && depth > 0));
            i += 1;
        }
        toks_of.push((s.file.clone(), out));
    }
    // Where each method is defined: `fn name` directly inside an `impl Checker` block.
    let mut defined: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (file, toks) in &toks_of {
        for w in toks.windows(2) {
            if let [(Tok::Ident(f), true), (Tok::Ident(name), true)] = w {
                if f == "fn" {
                    defined
                        .entry(name.clone())
                        .or_default()
                        .insert(file.clone());
                }
            }
        }
    }
    let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (file, toks) in &toks_of {
        let deps = g.entry(file.clone()).or_default();
        for w in toks.windows(3) {
            let [(Tok::Ident(recv), in_impl), (Tok::Dot, _), (Tok::Ident(name), _)] = w else {
                continue;
            };
            let on_checker =
                (recv == "self" && *in_impl) || ["ck", "me", "checker"].contains(&recv.as_str());
            if !on_checker {
                continue;
            }
            for d in defined.get(name).into_iter().flatten() {
                if d != file {
                    deps.insert(d.clone());
                }
            }
        }
    }
    g
}

/// The passes of `check/` call each other's `impl Checker` methods in one direction: a
/// method call names no path, so the import test cannot see it, and this one does.
#[test]
fn the_checker_methods_of_check_are_called_in_one_direction() {
    let g = method_graph(&sources());
    // The reader sees the calls it must: the statement machine calls the passes.
    assert!(g["src/check/checker.rs"].contains("src/check/branches.rs"));
    assert!(g["src/check/decide.rs"].contains("src/check/witness.rs"));
    let found = cycles(&g);
    assert!(
        found.is_empty(),
        "the checker methods of check/ are called in a cycle:\n{}",
        found
            .iter()
            .map(|c| format!("  {}\n{}", c.join(", "), edges_within(&g, c)))
            .collect::<Vec<_>>()
            .join("\n")
    );
}

/// The most lines of code a file of `src/` may have: a file that grows past it is split by
/// meaning into submodules.
const MAX_LINES_OF_CODE: usize = 1000;

/// The lines of code of a source text: its non-blank lines that are not `//` comments (doc
/// comments are comments too), up to the first `#[cfg(test)]`, after which the unit tests
/// are.
fn lines_of_code(text: &str) -> usize {
    text.lines()
        .map(str::trim)
        .take_while(|l| !l.starts_with("#[cfg(test)]"))
        .filter(|l| !l.is_empty() && !l.starts_with("//"))
        .count()
}

#[test]
fn lines_of_code_leave_out_blank_lines_comments_and_unit_tests() {
    let text = "//! A module.\n\nuse std::fmt;\n/// An item.\nfn f() {\n    // a remark\n    let _ = 1; // a tail\n}\n\n#[cfg(test)]\nmod tests {\n    fn g() {}\n}\n";
    assert_eq!(lines_of_code(text), 4);
    assert_eq!(lines_of_code(""), 0);
}

#[test]
fn no_file_of_src_has_more_than_the_most_lines_of_code() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut counted = 0;
    let mut over = Vec::new();
    for p in rust_files(&root.join("src")) {
        if p.file_name().is_some_and(|n| n == "tests.rs") {
            continue;
        }
        let text = std::fs::read_to_string(&p)
            .unwrap_or_else(|e| panic!("cannot read {}: {e}", p.display()));
        let n = lines_of_code(&text);
        counted += 1;
        if n > MAX_LINES_OF_CODE {
            let rel = p.strip_prefix(root).unwrap_or(&p);
            over.push(format!("  {}: {n}", rel.display()));
        }
    }
    assert!(counted > 0, "no file under src/");
    assert!(
        over.is_empty(),
        "these files of src/ have more than {MAX_LINES_OF_CODE} lines of code (split them by \
         meaning into submodules):\n{}",
        over.join("\n")
    );
}
