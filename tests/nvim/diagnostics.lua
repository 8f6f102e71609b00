-- Opens a file in headless Neovim with `quatlab lsp` attached, waits for the diagnostics the
-- server publishes and writes them to a file, one a line: `LINE:COL SEVERITY CODE message`
-- (1-based line and column, the message's lines joined by ` | `).
--
--   QUATLAB=path/to/quatlab QUATLAB_FILE=notes.proof QUATLAB_OUT=out.txt \
--     nvim --headless --clean -c 'luafile tests/nvim/diagnostics.lua'
--
-- Written for Neovim 0.7 (Debian's): `vim.lsp.start_client` and `vim.lsp.buf_attach_client`.
local exe = os.getenv("QUATLAB")
local file = os.getenv("QUATLAB_FILE")
local out_path = os.getenv("QUATLAB_OUT")
local out = assert(io.open(out_path, "w"))

vim.cmd("edit " .. vim.fn.fnameescape(file))
local buf = vim.api.nvim_get_current_buf()
local published = false

local client_id = vim.lsp.start_client({
  name = "quatlab",
  cmd = { exe, "lsp" },
  root_dir = vim.fn.fnamemodify(file, ":p:h"),
  handlers = {
    ["textDocument/publishDiagnostics"] = function(err, result, ctx, config)
      vim.lsp.diagnostic.on_publish_diagnostics(err, result, ctx, config)
      published = true
    end,
  },
})
if not client_id then
  out:write("ERROR: the client did not start\n")
  out:close()
  vim.cmd("cquit 1")
end
vim.lsp.buf_attach_client(buf, client_id)

if not vim.wait(60000, function() return published end, 20) then
  out:write("TIMEOUT: no diagnostics\n")
  out:close()
  vim.cmd("cquit 1")
end

for _, d in ipairs(vim.diagnostic.get(buf)) do
  local code = d.code or (d.user_data and d.user_data.lsp and d.user_data.lsp.code) or ""
  out:write(string.format("%d:%d %s %s %s\n", d.lnum + 1, d.col + 1,
    vim.diagnostic.severity[d.severity], code, (d.message:gsub("\n", " | "))))
end

-- The server's hover at the first diagnostic, as the client receives it.
local first = vim.diagnostic.get(buf)[1]
if first then
  local params = {
    textDocument = { uri = vim.uri_from_bufnr(buf) },
    position = { line = first.lnum, character = first.col },
  }
  local res = vim.lsp.buf_request_sync(buf, "textDocument/hover", params, 60000)
  for _, r in pairs(res or {}) do
    if r.result and r.result.contents then
      out:write("HOVER " .. (r.result.contents.value:gsub("\n", " | ")) .. "\n")
    end
  end
end

out:close()
vim.lsp.stop_client(client_id)
vim.cmd("qall!")
