#!/bin/sh
# Seeds corpus/check with the lecture proofs and the data-driven inputs: each whole file, and
# each of its sections on its own (after the file's header: title and declarations), so that
# the fuzzer also starts from small, fast inputs. The lecture's literate documents contribute
# their proof text: their quatlab blocks, in order. Run from the fuzz/ directory.
set -eu
out=corpus/check
mkdir -p "$out"
lecture=$(mktemp -d)
trap 'rm -rf "$lecture"' EXIT
for f in ../proofs/*.md; do
    awk '/^```quatlab/ { inblock = 1; next } /^```/ { inblock = 0; next } inblock' "$f" \
        > "$lecture/$(basename "$f" .md).proof"
done
for f in "$lecture"/*.proof ../tests/data/*/*.proof; do
    name=$(basename "$f" .proof)
    cp "$f" "$out/$name.proof"
    awk -v out="$out" -v name="$name" '
        /^section:/ { n++; file = sprintf("%s/%s-section%d.proof", out, name, n); printf "%s", header > file }
        n == 0 { header = header $0 "\n"; next }
        { print > file }
    ' "$f"
done
ls "$out" | wc -l
