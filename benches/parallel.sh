#!/usr/bin/env bash
# Parallel checking of a directory: `quatlab check DIR` on one core and on two.
#
# Builds a temporary directory of 600 lecture files (copies of proofs/*.md under distinct
# names), times the release binary on it with `taskset -c 0` (one core) and without (all the
# cores the process may use; two on the reference machine), three times each, and prints each
# run, the medians and the ratio two-core / one-core of the medians (and of the best runs).
# The outputs of the two configurations are also compared: they must be identical.
#
# Usage: benches/parallel.sh [COPIES_TOTAL] [REPEATS]     (defaults: 600 and 3)

set -euo pipefail

cd "$(dirname "$0")/.."
total=${1:-600}
repeats=${2:-3}

command -v taskset >/dev/null || { echo "parallel.sh: taskset (util-linux) is needed" >&2; exit 2; }

cargo build --release --quiet
bin=target/release/quatlab

dir=$(mktemp -d "${TMPDIR:-/tmp}/quatlab-parallel.XXXXXX")
trap 'rm -rf "$dir" "$dir.one" "$dir.two"' EXIT

sources=(proofs/*.md)
n=${#sources[@]}
for ((i = 0; i < total; i++)); do
    src=${sources[i % n]}
    printf -v name '%04d-%s' "$i" "$(basename "$src")"
    cp "$src" "$dir/$name"
done
echo "directory: $total files (copies of the $n files in proofs/), $(nproc) cores visible"

# Seconds (with nanoseconds) of one run; the report goes to a file, the exit status is kept.
time_run() {
    local out=$1
    shift
    local t0 t1 rc
    t0=$(date +%s.%N)
    set +e
    "$@" >"$out"
    rc=$?
    set -e
    t1=$(date +%s.%N)
    if ((rc > 1)); then
        echo "parallel.sh: quatlab exited with $rc" >&2
        exit 2
    fi
    echo "$t1 - $t0" | bc -l
}

median() { printf '%s\n' "$@" | sort -g | awk '{a[NR] = $1} END {print a[int((NR + 1) / 2)]}'; }
best() { printf '%s\n' "$@" | sort -g | head -n 1; }

one=()
two=()
for ((r = 1; r <= repeats; r++)); do
    t1=$(time_run "$dir.one" taskset -c 0 "$bin" check "$dir")
    t2=$(time_run "$dir.two" "$bin" check "$dir")
    one+=("$t1")
    two+=("$t2")
    printf 'run %d: one core %.3f s, two cores %.3f s\n' "$r" "$t1" "$t2"
done
if ! cmp -s "$dir.one" "$dir.two"; then
    echo "parallel.sh: the one-core and two-core reports differ" >&2
    exit 1
fi

m1=$(median "${one[@]}")
m2=$(median "${two[@]}")
b1=$(best "${one[@]}")
b2=$(best "${two[@]}")
printf 'median: one core %.3f s, two cores %.3f s\n' "$m1" "$m2"
printf 'ratio two-core/one-core: %.3f (median), %.3f (best runs); target at most 0.65\n' \
    "$(echo "$m2 / $m1" | bc -l)" "$(echo "$b2 / $b1" | bc -l)"
