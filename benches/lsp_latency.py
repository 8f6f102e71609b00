#!/usr/bin/env python3
"""The latency of `quatlab lsp` from didChange to publishDiagnostics, as benches/lsp_latency.rs
measures it, for a machine where the Rust bench is slow to build:

    cargo build --release && python3 benches/lsp_latency.py [FILE...]

Each document is opened, then one step line is edited ROUNDS times (a comment naming the round
appended, so every text is new and nothing comes from the cache of an earlier text), and each
change is timed until the diagnostics of its version arrive."""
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

print(f"didChange → publishDiagnostics after a one-line edit of a step ({ROUNDS} edits each)")
print(f"{'file':<40} {'lines':>6} {'edit':>6} {'open':>10} {'median':>10} {'worst':>10}")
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
    times = []
    src = text.split("\n")
    for k in range(1, ROUNDS + 1):
        new = "\n".join(l + f"  # edit {k}" if i == line else l for i, l in enumerate(src))
        t = time.perf_counter()
        s.notify("textDocument/didChange", {"textDocument": {"uri": uri, "version": k}, "contentChanges": [{"text": new}]})
        s.diagnostics(uri, k)
        times.append(time.perf_counter() - t)
    s.request("shutdown", None)
    s.notify("exit", None)
    s.p.wait()
    times.sort()
    print(f"{f:<40} {len(src):>6} {line + 1:>6} {opened*1e3:>8.1f}ms {times[len(times)//2]*1e3:>8.1f}ms {times[-1]*1e3:>8.1f}ms")
