// The quatlab extension: starts `quatlab lsp` over stdio for *.proof files and for Markdown
// documents (the server decides which Markdown files are proof documents: those with a
// ```quatlab block), and restarts it when the binary's path changes.
"use strict";

const vscode = require("vscode");
const { LanguageClient, TransportKind } = require("vscode-languageclient/node");

let client = null;

function serverOptions() {
  const command = vscode.workspace.getConfiguration("quatlab").get("path") || "quatlab";
  const run = { command, args: ["lsp"], transport: TransportKind.stdio };
  return { run, debug: run };
}

async function start(context) {
  client = new LanguageClient("quatlab", "quatlab", serverOptions(), {
    documentSelector: [
      { scheme: "file", language: "quatlab" },
      { scheme: "file", language: "markdown" },
      { scheme: "untitled", language: "quatlab" },
    ],
    synchronize: {
      fileEvents: vscode.workspace.createFileSystemWatcher("**/*.{proof,md}"),
    },
  });
  try {
    await client.start();
  } catch (e) {
    vscode.window.showErrorMessage(
      `quatlab: cannot start \`${serverOptions().run.command} lsp\` (set "quatlab.path"): ${e.message || e}`
    );
  }
}

async function stop() {
  if (client) {
    const c = client;
    client = null;
    await c.stop();
  }
}

async function activate(context) {
  context.subscriptions.push(
    vscode.commands.registerCommand("quatlab.restartServer", async () => {
      await stop();
      await start(context);
    }),
    vscode.workspace.onDidChangeConfiguration(async (e) => {
      if (e.affectsConfiguration("quatlab.path")) {
        await stop();
        await start(context);
      }
    })
  );
  await start(context);
}

function deactivate() {
  return stop();
}

module.exports = { activate, deactivate };
