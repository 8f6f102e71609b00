-- Run after Neovim has opened a file with a configuration that attaches `quatlab lsp` itself
-- (README's, `docs/screenshots/init.lua`): waits for the diagnostics of the current buffer and
-- writes them to QUATLAB_OUT, one a line: `LINE:COL SEVERITY message` (1-based, the message's
-- lines joined by ` | `), and the names of the clients attached.
--
--   QUATLAB_OUT=out.txt nvim --headless -u docs/screenshots/init.lua \
--     -c 'luafile tests/nvim/configured.lua' notes.proof
local out = assert(io.open(os.getenv("QUATLAB_OUT"), "w"))
local buf = vim.api.nvim_get_current_buf()
if not vim.wait(60000, function() return #vim.diagnostic.get(buf) > 0 end, 20) then
  out:write("TIMEOUT: no diagnostics\n")
end
for _, c in pairs(vim.lsp.buf_get_clients(buf)) do
  out:write("CLIENT " .. c.name .. "\n")
end
for _, d in ipairs(vim.diagnostic.get(buf)) do
  out:write(string.format("%d:%d %s %s\n", d.lnum + 1, d.col + 1,
    vim.diagnostic.severity[d.severity], (d.message:gsub("\n", " | "))))
end
out:close()
vim.cmd("qall!")
