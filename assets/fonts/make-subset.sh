#!/usr/bin/env bash
# Rebuilds quatlab-math.woff2, the math font embedded in every HTML handout, from Latin Modern
# Math (GUST Font License; Debian: apt-get install fonts-lmodern) with fontTools
# (pip install fonttools brotli).
#
# The subset keeps what the handouts set in MathML: ASCII, Latin-1 signs, Greek, the
# mathematical italic letters that single-letter <mi> elements are drawn with, the operators,
# fences, radicals and arrows, and the whole MATH table, whose glyph variants and assemblies
# (stretched brackets, bars, radicals, arrows) fontTools keeps by closure. As the licence
# requests of derived works, the subset carries a new name, "Quatlab Math".
set -euo pipefail
cd "$(dirname "$0")"

src="${LM_MATH:-/usr/share/texmf/fonts/opentype/public/lm-math/latinmodern-math.otf}"
[ -f "$src" ] || { echo "missing $src (apt-get install fonts-lmodern)" >&2; exit 1; }

unicodes=(
  U+0020-007E                       # ASCII
  U+00A0 U+00AC U+00B0-00B7 U+00B9 U+00D7 U+00F7  # nbsp ¬ ° ± ² ³ ´ µ · ¹ × ÷
  U+0131 U+0237                     # dotless i, j
  U+0391-03A9 U+03B1-03C9 U+03D1 U+03D5 U+03D6 U+03F0 U+03F1 U+03F5  # Greek
  U+2016 U+2020 U+2021 U+2026 U+2032-2034 U+2044 U+205F  # ‖ † ‡ … ′ ″ ‴ ⁄ medium space
  U+2061-2064                       # invisible operators
  U+2102 U+2115 U+211A U+211D U+2124 U+2113  # ℂ ℕ ℚ ℝ ℤ ℓ
  U+2190-2199 U+21A6 U+21D0-21D5    # arrows
  U+2200-2209 U+2212-221E U+2220-2228 U+2236 U+223C U+2243 U+2245 U+2248  # operators:
  U+2260-2265 U+226A U+226B U+2282-2287 U+2295-2297 U+22A4 U+22A5 U+22C0-22C6   # ∀…∉ ∏ ∑ − ∓ ∗ ∘ √ ∝ ∞
  U+22EE-22F1                       # ∼ ≈ ≠ ≤ ≥ ⊂ ⊕ ⊗ ⋅ ⋆ ⋮ ⋯ ⋱
  U+2308-230B U+2329 U+232A         # ceilings, floors, angle brackets
  U+23B4 U+23B5 U+23DC-23E1         # over- and under-brackets, braces, parentheses
  U+27E6-27EF                       # white brackets, angle brackets
  U+1D434-1D467 U+1D6A4 U+1D6A5     # mathematical italic Latin, dotless i, j
  U+1D6E2-1D71B                     # mathematical italic Greek
)

pyftsubset "$src" \
  --unicodes="$(IFS=,; echo "${unicodes[*]}")" \
  --layout-features='kern,mark,mkmk' \
  --no-hinting \
  --desubroutinize \
  --name-IDs='*' \
  --flavor=woff2 \
  --output-file=quatlab-math.tmp.woff2

python3 - <<'PY'
from fontTools.ttLib import TTFont
f = TTFont("quatlab-math.tmp.woff2", recalcTimestamp=False)
assert "MATH" in f, "the subset lost its MATH table"
names = {1: "Quatlab Math", 2: "Regular", 3: "Quatlab Math subset of Latin Modern Math 1.959",
         4: "Quatlab Math", 6: "QuatlabMath-Regular", 16: "Quatlab Math", 17: "Regular"}
table = f["name"]
for rec in list(table.names):
    if rec.nameID in names:
        table.removeNames(nameID=rec.nameID)
for nid, text in names.items():
    table.setName(text, nid, 3, 1, 0x409)
    table.setName(text, nid, 1, 0, 0)
# Latin Modern Math draws the invisible operators (function application, invisible times,
# separator, plus) as visible boxes almost an em wide: make them empty and of no width.
from fontTools.pens.t2CharStringPen import T2CharStringPen
cmap = f.getBestCmap()
for cp in range(0x2061, 0x2065):
    g = cmap.get(cp)
    if g is None:
        continue
    f["hmtx"][g] = (0, 0)
    if "CFF " in f:
        cs = f["CFF "].cff.topDictIndex[0].CharStrings
        pen = T2CharStringPen(0, None)
        empty = pen.getCharString(private=cs[g].private, globalSubrs=cs[g].globalSubrs)
        cs[g] = empty
# Describe the change in the font itself (name ID 5, version).
table.setName("Version 1.959; subset for quatlab handouts", 5, 3, 1, 0x409)
# CFF fonts also carry their name in the CFF table.
if "CFF " in f:
    cff = f["CFF "].cff
    cff.fontNames = ["QuatlabMath-Regular"]
    top = cff.topDictIndex[0]
    top.FullName = "Quatlab Math"
    top.FamilyName = "Quatlab Math"
f.flavor = "woff2"
f.save("quatlab-math.woff2")
PY
rm -f quatlab-math.tmp.woff2
ls -l quatlab-math.woff2
