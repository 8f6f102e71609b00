#!/usr/bin/env python3
"""The latency of `quatlab lsp` from didChange to publishDiagnostics, as benches/lsp_latency.rs
measures it, for a machine where the Rust bench is slow to build:

    cargo build --release && python3 benches/lsp_latency.py [FILE...]

Each document is opened, then one step line is edited ROUNDS times (a comment naming the round
appended, so every text is new and nothing comes from the cache of an earlier text), and each
change is timed until the diagnostics of its version arrive. Then, as pressing Enter does, lines
are inserted above that step ROUNDS times (1, 2 or 3 comment lines, a different number each
round, so every statement below is at other lines than in the text before; the step keeps the
last edit's text), each timed the same way."""
import json, subprocess, sys, time

ROUNDS = 21
EXE = "./target/release/quatlab"
FILES = sys.argv[1:] or [
    "proofs/01-euler-transforms.md", "proofs/03-keyframes.md", "proofs/08-qpq-rotation.md",
    "proofs/10-quaternion-matrix.md", "proofs/05-conjugate.md", "tests/data/ok/half-angle-with.proof",
]

def step_lines(text):
    md = "```quatlab" in text
    inside, out = not md, []
    for i, l in enumerate(text.split("\n")):
        t = l.lstrip("> ")
        if md and t.startswith("```"):
            inside = (not inside) and t.startswith("```quatlab")
            continue
        if inside and t.startswith("= ") and '"' not in t and "#" not in t:
            out.append(i)
    return out

class Server:
    def __init__(self):
        self.p = subprocess.Popen([EXE, "lsp"], stdin=subprocess.PIPE, stdout=subprocess.PIPE)
        self.id = 0
    def send(self, msg):
        body = json.dumps(msg).encode()
        self.p.stdin.write(b"Content-Length: %d\r\n\r\n" % len(body) + body)
        self.p.stdin.flush()
    def read(self):
        n = None
        while True:
            line = self.p.stdout.readline().strip()
            if not line:
                break
            if line.lower().startswith(b"content-length:"):
                n = int(line.split(b":")[1])
        return json.loads(self.p.stdout.read(n))
    def request(self, method, params):
        self.id += 1
        self.send({"jsonrpc": "2.0", "id": self.id, "method": method, "params": params})
        while True:
            m = self.read()
            if m.get("id") == self.id and "method" not in m:
                return m
    def notify(self, method, params):
        self.send({"jsonrpc": "2.0", "method": method, "params": params})
    def diagnostics(self, uri, version):
        while True:
            m = self.read()
            if m.get("method") == "textDocument/publishDiagnostics" and m["params"]["uri"] == uri \
                    and m["params"].get("version") == version:
                return m["params"]["diagnostics"]

def timed(s, uri, texts, first):
    times = []
    for k, new in enumerate(texts, first):
        t = time.perf_counter()
        s.notify("textDocument/didChange", {"textDocument": {"uri": uri, "version": k}, "contentChanges": [{"text": new}]})
        s.diagnostics(uri, k)
        times.append(time.perf_counter() - t)
    times.sort()
    return times[len(times) // 2], times[-1]

ms = lambda x: f"{x*1e3:>8.1f}ms"
print(f"didChange → publishDiagnostics ({ROUNDS} changes each): a one-line edit of a step, and lines inserted above it")
print(f"{'file':<40} {'lines':>6} {'edit':>6} {'open':>10} {'edit med':>10} {'worst':>10} {'ins med':>10} {'worst':>10}")
for f in FILES:
    text = open(f).read()
    lines = step_lines(text)
    if not lines:
        print(f"{f:<40} (no step line to edit)")
        continue
    line = lines[len(lines) // 2]
    s = Server()
    s.request("initialize", {"processId": None, "rootUri": None, "capabilities": {}})
    s.notify("initialized", {})
    uri = "file:///bench/" + f.replace("/", "_")
    t0 = time.perf_counter()
    s.notify("textDocument/didOpen", {"textDocument": {"uri": uri, "languageId": "quatlab", "version": 0, "text": text}})
    s.diagnostics(uri, 0)
    opened = time.perf_counter() - t0
    src = text.split("\n")
    edits = ["\n".join(l + f"  # edit {k}" if i == line else l for i, l in enumerate(src))
             for k in range(1, ROUNDS + 1)]
    edit = timed(s, uri, edits, 1)
    last = edits[-1].split("\n")
    inserts = ["\n".join(last[:line] + [f"# note {k}.{j}" for j in range(k % 3 + 1)] + last[line:])
               for k in range(1, ROUNDS + 1)]
    insert = timed(s, uri, inserts, ROUNDS + 1)
    s.request("shutdown", None)
    s.notify("exit", None)
    s.p.wait()
    print(f"{f:<40} {len(src):>6} {line + 1:>6} {ms(opened)} {ms(edit[0])} {ms(edit[1])} {ms(insert[0])} {ms(insert[1])}")
