//! `quatlab lsp`: a Language Server Protocol server over standard input and output for
//! `*.proof` files and literate `*.md` documents.
//!
//! The main thread reads the protocol (`lsp-server`, with `lsp-types`): it keeps each open
//! document's text (full-document sync), answers hovers (`hover`) and code actions (the quick
//! fixes [`actions`] made with the last diagnostics), and hands every new version of a
//! document to one worker thread. The worker checks it ([`incremental`]: only what the edit
//! can affect), turns the trace into diagnostics ([`diagnostics`]) and publishes them unless a
//! newer version of the document has arrived meanwhile; a newer version also stops a check in
//! progress between two statements. Every exact value lives and dies on the thread that
//! computes it; only the finished diagnostics cross threads.
//!
//! Like `render`, the server is a client of `driver` and `check`: nothing below it names it.

pub mod actions;
pub mod diagnostics;
pub mod document;
pub(crate) mod hover;
pub mod incremental;
pub(crate) mod shift;

use document::{Doc, Encoding};
use lsp_server::{Connection, ErrorCode, Message, Notification, Request, Response};
use lsp_types::notification::{
    DidChangeTextDocument, DidCloseTextDocument, DidOpenTextDocument, DidSaveTextDocument,
    Notification as _, PublishDiagnostics,
};
use lsp_types::request::{CodeActionRequest, HoverRequest, Request as _};
use lsp_types::{
    CodeActionOrCommand, CodeActionParams, CodeActionProviderCapability, HoverParams,
    HoverProviderCapability, InitializeParams, PositionEncodingKind, PublishDiagnosticsParams,
    SaveOptions, ServerCapabilities, TextDocumentSyncCapability, TextDocumentSyncKind,
    TextDocumentSyncOptions, TextDocumentSyncSaveOptions, Uri,
};
use std::collections::HashMap;
use std::path::Path;
use std::sync::{mpsc, Arc, Mutex};

/// What the server remembers of the documents, shared by the two threads.
#[derive(Default)]
struct Shared {
    /// The newest version of each open document, by its URI.
    latest: HashMap<String, i32>,
    /// The quick fixes of each document's last published diagnostics, with its version.
    actions: HashMap<String, (i32, Vec<lsp_types::CodeAction>)>,
}

/// Work for the checking thread.
enum Job {
    /// Check this version of a document.
    Check {
        uri: Uri,
        version: i32,
        text: String,
    },
    /// The document was closed: forget it.
    Close(Uri),
}

/// The path a document is shown as, and its kind, from its URI.
fn path_of(uri: &Uri) -> (String, crate::driver::FileKind) {
    let s = uri.as_str();
    let path = s.strip_prefix("file://").unwrap_or(s).to_string();
    let kind = crate::driver::FileKind::of(Path::new(&path));
    (path, kind)
}

/// The position encoding: UTF-8 when the client offers it, else the protocol's UTF-16.
fn negotiate(p: &InitializeParams) -> Encoding {
    let offered = p
        .capabilities
        .general
        .as_ref()
        .and_then(|g| g.position_encodings.as_ref());
    match offered {
        Some(v) if v.contains(&PositionEncodingKind::UTF8) => Encoding::Utf8,
        _ => Encoding::Utf16,
    }
}

/// Runs the server on standard input and output until the client says `exit`; the exit
/// status is 0 after a `shutdown`, else 1 (as the protocol asks), 2 if the protocol broke.
pub fn run() -> i32 {
    let (conn, reader, writer) = stdio();
    let code = serve(&conn);
    drop(conn);
    // The reader may be blocked on standard input, which the client may keep open: it ends
    // with the process. The writer ends when every sender is gone, after the last message.
    drop(reader);
    let _ = writer.join();
    code
}

/// A connection over standard input and output with `Content-Length` framing. Unlike
/// `Connection::stdio`, a frame that is not a JSON-RPC message is skipped (and logged on
/// standard error) rather than ending the connection.
fn stdio() -> (
    Connection,
    std::thread::JoinHandle<()>,
    std::thread::JoinHandle<()>,
) {
    use std::io::{BufRead, Read, Write};
    let (to_client, outgoing) = crossbeam_channel::unbounded::<Message>();
    let (incoming, from_client) = crossbeam_channel::unbounded::<Message>();
    let writer = std::thread::spawn(move || {
        let stdout = std::io::stdout();
        let mut out = stdout.lock();
        for msg in outgoing {
            if msg.write(&mut out).is_err() {
                break;
            }
            let _ = out.flush();
        }
    });
    let reader = std::thread::spawn(move || {
        let stdin = std::io::stdin();
        let mut input = stdin.lock();
        loop {
            let mut len: Option<usize> = None;
            let mut header = String::new();
            loop {
                header.clear();
                match input.read_line(&mut header) {
                    Ok(0) | Err(_) => return,
                    Ok(_) => {}
                }
                let h = header.trim_end();
                if h.is_empty() {
                    break;
                }
                if let Some((name, value)) = h.split_once(':') {
                    if name.eq_ignore_ascii_case("content-length") {
                        len = value.trim().parse().ok();
                    }
                }
            }
            let Some(len) = len else { continue };
            let mut body = vec![0u8; len];
            if input.read_exact(&mut body).is_err() {
                return;
            }
            match serde_json::from_slice::<Message>(&body) {
                Ok(m) => {
                    if incoming.send(m).is_err() {
                        return;
                    }
                }
                // Without an id to answer, the message is skipped (and said so on the log).
                Err(e) => {
                    eprintln!("quatlab lsp: a message that is not JSON-RPC was skipped: {e}");
                }
            }
        }
    });
    (
        Connection {
            sender: to_client,
            receiver: from_client,
        },
        reader,
        writer,
    )
}

/// Serves one connection (also an in-memory one, for tests); the exit status as [`run`]'s.
pub fn serve(conn: &Connection) -> i32 {
    let (id, params) = match conn.initialize_start() {
        Ok(x) => x,
        Err(e) => {
            eprintln!("quatlab lsp: {e}");
            return 2;
        }
    };
    let init: InitializeParams = serde_json::from_value(params).unwrap_or_default();
    let enc = negotiate(&init);
    let caps = ServerCapabilities {
        position_encoding: Some(match enc {
            Encoding::Utf8 => PositionEncodingKind::UTF8,
            Encoding::Utf16 => PositionEncodingKind::UTF16,
        }),
        text_document_sync: Some(TextDocumentSyncCapability::Options(
            TextDocumentSyncOptions {
                open_close: Some(true),
                change: Some(TextDocumentSyncKind::FULL),
                save: Some(TextDocumentSyncSaveOptions::SaveOptions(SaveOptions {
                    include_text: Some(true),
                })),
                ..Default::default()
            },
        )),
        hover_provider: Some(HoverProviderCapability::Simple(true)),
        code_action_provider: Some(CodeActionProviderCapability::Simple(true)),
        ..Default::default()
    };
    let result = serde_json::json!({
        "capabilities": caps,
        "serverInfo": { "name": "quatlab", "version": env!("CARGO_PKG_VERSION") },
    });
    if let Err(e) = conn.initialize_finish(id, result) {
        eprintln!("quatlab lsp: {e}");
        return 2;
    }

    let shared = Arc::new(Mutex::new(Shared::default()));
    let (jobs, rx) = mpsc::channel::<Job>();
    let worker = {
        let shared = Arc::clone(&shared);
        let sender = conn.sender.clone();
        // Checking recurses as deep as the expressions nest: a main thread's stack and more.
        std::thread::Builder::new()
            .name("quatlab-check".into())
            .stack_size(64 << 20)
            .spawn(move || work(rx, shared, sender, enc))
    };
    let mut texts: HashMap<String, (i32, String)> = HashMap::new();
    let mut shut_down = false;
    let mut code = 1;
    for msg in &conn.receiver {
        match msg {
            Message::Request(req) => {
                if req.method == lsp_types::request::Shutdown::METHOD {
                    shut_down = true;
                    let _ = conn
                        .sender
                        .send(Response::new_ok(req.id, serde_json::Value::Null).into());
                    continue;
                }
                if shut_down {
                    let _ = conn.sender.send(
                        Response::new_err(
                            req.id,
                            ErrorCode::InvalidRequest as i32,
                            "the server is shutting down".into(),
                        )
                        .into(),
                    );
                    continue;
                }
                let resp = request(req, &texts, &shared, enc);
                let _ = conn.sender.send(resp.into());
            }
            Message::Notification(n) => {
                if n.method == lsp_types::notification::Exit::METHOD {
                    code = if shut_down { 0 } else { 1 };
                    break;
                }
                notification(n, &mut texts, &shared, &jobs);
            }
            Message::Response(_) => {}
        }
    }
    drop(jobs);
    if let Ok(w) = worker {
        let _ = w.join();
    }
    code
}

/// Answers a request.
fn request(
    req: Request,
    texts: &HashMap<String, (i32, String)>,
    shared: &Mutex<Shared>,
    enc: Encoding,
) -> Response {
    let id = req.id.clone();
    match req.method.as_str() {
        HoverRequest::METHOD => {
            let Ok(p) = serde_json::from_value::<HoverParams>(req.params) else {
                return invalid(id);
            };
            let uri = &p.text_document_position_params.text_document.uri;
            let pos = p.text_document_position_params.position;
            let hover = texts.get(uri.as_str()).and_then(|(_, text)| {
                let (path, kind) = path_of(uri);
                std::panic::catch_unwind(|| {
                    let doc = Doc::new(&path, text, kind);
                    hover::hover(&doc, pos, enc)
                })
                .ok()
                .flatten()
            });
            Response::new_ok(id, hover)
        }
        CodeActionRequest::METHOD => {
            let Ok(p) = serde_json::from_value::<CodeActionParams>(req.params) else {
                return invalid(id);
            };
            let uri = &p.text_document.uri;
            let current = texts.get(uri.as_str()).map(|(v, _)| *v);
            let guard = shared.lock().unwrap_or_else(|e| e.into_inner());
            let mut out: Vec<CodeActionOrCommand> = Vec::new();
            if let Some((version, actions)) = guard.actions.get(uri.as_str()) {
                // Fixes made for an older text would edit the wrong place.
                if Some(*version) == current {
                    for a in actions {
                        let touches =
                            a.diagnostics.iter().flatten().any(|d| {
                                d.range.start <= p.range.end && p.range.start <= d.range.end
                            });
                        if touches {
                            out.push(CodeActionOrCommand::CodeAction(a.clone()));
                        }
                    }
                }
            }
            Response::new_ok(id, out)
        }
        _ => Response::new_err(
            id,
            ErrorCode::MethodNotFound as i32,
            format!("quatlab lsp does not serve `{}`", req.method),
        ),
    }
}

/// The answer to a request whose parameters do not parse.
fn invalid(id: lsp_server::RequestId) -> Response {
    Response::new_err(
        id,
        ErrorCode::InvalidParams as i32,
        "invalid parameters".into(),
    )
}

/// Handles a notification about a document.
fn notification(
    n: Notification,
    texts: &mut HashMap<String, (i32, String)>,
    shared: &Mutex<Shared>,
    jobs: &mpsc::Sender<Job>,
) {
    let check =
        |texts: &mut HashMap<String, (i32, String)>, uri: Uri, version: i32, text: String| {
            texts.insert(uri.as_str().to_string(), (version, text.clone()));
            let mut g = shared.lock().unwrap_or_else(|e| e.into_inner());
            g.latest.insert(uri.as_str().to_string(), version);
            drop(g);
            let _ = jobs.send(Job::Check { uri, version, text });
        };
    match n.method.as_str() {
        DidOpenTextDocument::METHOD => {
            if let Ok(p) = serde_json::from_value::<lsp_types::DidOpenTextDocumentParams>(n.params)
            {
                let d = p.text_document;
                check(texts, d.uri, d.version, d.text);
            }
        }
        DidChangeTextDocument::METHOD => {
            if let Ok(p) =
                serde_json::from_value::<lsp_types::DidChangeTextDocumentParams>(n.params)
            {
                // Full-document sync: the last change is the whole new text.
                if let Some(c) = p.content_changes.into_iter().last() {
                    check(texts, p.text_document.uri, p.text_document.version, c.text);
                }
            }
        }
        DidSaveTextDocument::METHOD => {
            if let Ok(p) = serde_json::from_value::<lsp_types::DidSaveTextDocumentParams>(n.params)
            {
                let uri = p.text_document.uri;
                if let Some((version, old)) = texts.get(uri.as_str()).cloned() {
                    let text = p.text.unwrap_or(old);
                    check(texts, uri, version, text);
                }
            }
        }
        DidCloseTextDocument::METHOD => {
            if let Ok(p) = serde_json::from_value::<lsp_types::DidCloseTextDocumentParams>(n.params)
            {
                let uri = p.text_document.uri;
                texts.remove(uri.as_str());
                let mut g = shared.lock().unwrap_or_else(|e| e.into_inner());
                g.latest.remove(uri.as_str());
                g.actions.remove(uri.as_str());
                drop(g);
                let _ = jobs.send(Job::Close(uri));
            }
        }
        _ => {}
    }
}

/// The checking thread: takes the newest job of each document, checks it and publishes its
/// diagnostics, unless a newer version has come meanwhile.
fn work(
    rx: mpsc::Receiver<Job>,
    shared: Arc<Mutex<Shared>>,
    sender: crossbeam_channel::Sender<Message>,
    enc: Encoding,
) {
    let mut caches: HashMap<String, incremental::Incremental> = HashMap::new();
    let is_latest = |uri: &Uri, version: i32| {
        let g = shared.lock().unwrap_or_else(|e| e.into_inner());
        g.latest.get(uri.as_str()) == Some(&version)
    };
    while let Ok(first) = rx.recv() {
        // Of the jobs waiting, only the last of each document counts.
        let mut batch = vec![first];
        batch.extend(rx.try_iter());
        let mut pending: Vec<Job> = Vec::new();
        for job in batch {
            let uri = match &job {
                Job::Check { uri, .. } | Job::Close(uri) => uri.clone(),
            };
            pending
                .retain(|j| !matches!(j, Job::Check { uri: u, .. } | Job::Close(u) if *u == uri));
            pending.push(job);
        }
        for job in pending {
            match job {
                Job::Close(uri) => {
                    caches.remove(uri.as_str());
                    publish(&sender, uri, None, Vec::new());
                }
                Job::Check { uri, version, text } => {
                    if !is_latest(&uri, version) {
                        continue;
                    }
                    let (path, kind) = path_of(&uri);
                    let cancelled = || !is_latest(&uri, version);
                    // The checks catch their own panics (`incremental`); this is the backstop
                    // for the reading and the diagnostics around them.
                    let checked = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                        let doc = Doc::new(&path, &text, kind);
                        let cache = caches.entry(uri.as_str().to_string()).or_default();
                        let trace = cache.check(&doc, &cancelled)?;
                        Some(diagnostics::of_trace(&trace, &doc, &uri, enc))
                    }));
                    let out = match checked {
                        Ok(Some(out)) => out,
                        Ok(None) => continue,
                        Err(_) => {
                            caches.remove(uri.as_str());
                            internal_error()
                        }
                    };
                    let mut g = shared.lock().unwrap_or_else(|e| e.into_inner());
                    if g.latest.get(uri.as_str()) != Some(&version) {
                        continue;
                    }
                    g.actions
                        .insert(uri.as_str().to_string(), (version, out.actions));
                    drop(g);
                    publish(&sender, uri, Some(version), out.diagnostics);
                }
            }
        }
    }
}

/// The diagnostics of a document the server failed on: one error that says so.
fn internal_error() -> diagnostics::Published {
    diagnostics::Published {
        diagnostics: vec![lsp_types::Diagnostic {
            severity: Some(lsp_types::DiagnosticSeverity::ERROR),
            source: Some("quatlab".to_string()),
            message: "internal error: quatlab failed on this document (please report it)"
                .to_string(),
            ..Default::default()
        }],
        actions: Vec::new(),
    }
}

/// Sends `textDocument/publishDiagnostics`.
fn publish(
    sender: &crossbeam_channel::Sender<Message>,
    uri: Uri,
    version: Option<i32>,
    diagnostics: Vec<lsp_types::Diagnostic>,
) {
    let params = PublishDiagnosticsParams {
        uri,
        diagnostics,
        version,
    };
    let _ = sender.send(Notification::new(PublishDiagnostics::METHOD.to_string(), params).into());
}
