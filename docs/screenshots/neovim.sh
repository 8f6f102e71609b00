#!/bin/sh
# Takes docs/screenshots/neovim-diagnostics.png: Neovim in an xterm under Xvfb, with the
# configuration of README's "In the editor" (init.lua here) and `quatlab lsp` attached, the
# cursor on the refuted step of rotation.proof and its diagnostic opened in a float.
#
#   apt-get install xvfb xterm xdotool imagemagick fonts-dejavu-core neovim
#   cargo build --release && sh docs/screenshots/neovim.sh
#
# The float's colours are the one setting beside the configuration (Neovim 0.7's default float
# background is magenta on a 16-colour terminal).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
display=:${QUATLAB_DISPLAY:-77}
Xvfb "$display" -screen 0 1100x640x24 -nolisten tcp &
xvfb=$!
trap 'kill $xterm $xvfb 2>/dev/null || true' EXIT
sleep 2
export DISPLAY="$display"
PATH="$root/target/release:$PATH" xterm -tn xterm-256color -geometry 100x27+0+0 \
  -fa "DejaVu Sans Mono" -fs 11 -bg "#1c1c1c" -fg "#d0d0d0" \
  -e nvim -u "$here/init.lua" -c "highlight NormalFloat ctermbg=236 ctermfg=252" \
  "$here/rotation.proof" &
xterm=$!
sleep 6
win=$(xdotool search --class xterm | head -1)
xdotool windowfocus "$win"
# Line 15, the refuted claim; then its diagnostic in a float.
xdotool type --window "$win" --delay 30 "15G8|"
sleep 0.5
xdotool type --window "$win" --delay 20 ":lua vim.diagnostic.open_float()"
xdotool key --window "$win" Return
sleep 2
import -window root "$here/full.png"
convert "$here/full.png" -crop 910x520+0+0 +repage +dither -colors 64 "$here/neovim-diagnostics.png"
rm -f "$here/full.png"
