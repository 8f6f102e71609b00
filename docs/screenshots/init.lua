vim.api.nvim_create_autocmd({ "BufRead", "BufNewFile" }, {
  pattern = "*.proof",
  command = "setfiletype quatlab",
})
vim.api.nvim_create_autocmd("FileType", {
  pattern = { "quatlab", "markdown" },
  callback = function(args)
    local id = vim.lsp.start_client({ name = "quatlab", cmd = { "quatlab", "lsp" } })
    if id then
      vim.lsp.buf_attach_client(args.buf, id)
    end
  end,
})
