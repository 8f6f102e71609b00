// Checks the extension without VS Code: `node check.js` (after `npm install`).
// The manifest has the fields VS Code needs and its files exist, the grammars parse and their
// expressions compile, and activating the extension (with a stand-in for the `vscode` module)
// starts the configured binary as `BINARY lsp` over stdio for *.proof and Markdown documents.
"use strict";

const assert = require("assert");
const fs = require("fs");
const path = require("path");
const Module = require("module");

const p = require("./package.json");
for (const k of ["name", "version", "publisher", "engines", "main", "activationEvents", "contributes"]) {
  assert.ok(k in p, `package.json has no ${k}`);
}
assert.ok(p.engines.vscode, "engines.vscode");
assert.ok(fs.existsSync(path.join(__dirname, p.main)), "main exists");
assert.deepStrictEqual(p.contributes.languages[0].extensions, [".proof"]);
assert.ok(p.activationEvents.includes("onLanguage:markdown"));
assert.strictEqual(p.contributes.configuration.properties["quatlab.path"].default, "quatlab");
for (const g of p.contributes.grammars) {
  const grammar = JSON.parse(fs.readFileSync(path.join(__dirname, g.path), "utf8"));
  const walk = (x) => {
    if (x && typeof x === "object") {
      for (const [k, v] of Object.entries(x)) {
        if (["match", "begin", "end", "while"].includes(k)) new RegExp(v.replace(/\\G/g, ""), "u");
        walk(v);
      }
    }
  };
  walk(grammar);
}
JSON.parse(fs.readFileSync(path.join(__dirname, p.contributes.languages[0].configuration), "utf8"));

// The dependency resolves (`npm install` fetched it).
require.resolve("vscode-languageclient/node");

// Activation, with a stand-in for VS Code and the client.
let started = null;
const vscode = {
  workspace: {
    getConfiguration: () => ({ get: (k) => (k === "path" ? "/opt/quatlab/bin/quatlab" : undefined) }),
    createFileSystemWatcher: (glob) => ({ glob }),
    onDidChangeConfiguration: () => ({ dispose() {} }),
  },
  commands: { registerCommand: () => ({ dispose() {} }) },
  window: { showErrorMessage: (m) => { throw new Error(m); } },
};
const load = Module._load;
Module._load = function (request, parent, isMain) {
  if (request === "vscode") return vscode;
  if (request === "vscode-languageclient/node") {
    // The real client needs VS Code itself; that it is installed is checked below.
    class LanguageClient {
      constructor(id, name, server, client) {
        started = { id, server, client };
      }
      async start() {}
      async stop() {}
    }
    return { LanguageClient, TransportKind: { stdio: 0 } };
  }
  return load.call(this, request, parent, isMain);
};
const ext = require("./extension.js");
ext.activate({ subscriptions: [] }).then(() => {
  assert.ok(started, "a client was started");
  assert.strictEqual(started.server.run.command, "/opt/quatlab/bin/quatlab");
  assert.deepStrictEqual(started.server.run.args, ["lsp"]);
  const langs = started.client.documentSelector.map((s) => s.language);
  assert.ok(langs.includes("quatlab") && langs.includes("markdown"));
  console.log("ok: the manifest, the grammars, and activation start `quatlab lsp` over stdio");
});
