#!/bin/sh
# Fuzzes one target for a total wall-clock time, niced, one job at a time (`-jobs=1`).
# libFuzzer stops a job at its first finding (crash, timeout, out-of-memory); the finding is
# kept under artifacts/TARGET/ and a new job starts on the grown corpus until the time is
# used up. Each job's log is kept as logs/TARGET-N.log (its last lines hold the execution
# count); logs/summary.txt gets one line per call.
# Usage (from fuzz/, after `cargo fuzz build -s none -a TARGET`): ./run.sh TARGET SECONDS
# Further libFuzzer flags may be given in FUZZ_FLAGS (e.g. FUZZ_FLAGS=-len_control=0).
set -u
t=$1
total=$2
here=$(pwd)
bin=$here/target/x86_64-unknown-linux-gnu/release/$t
dict=""
[ -f "$t.dict" ] && dict="-dict=$here/$t.dict"
mkdir -p "corpus/$t" "artifacts/$t" logs "logs/work-$t"
start=$(date +%s)
n=$(ls logs | grep -c "^$t-[0-9]*\.log$")
while :; do
    left=$((total - ($(date +%s) - start)))
    [ "$left" -le 5 ] && break
    n=$((n + 1))
    # With -jobs, libFuzzer writes the job's output to fuzz-0.log in the working directory.
    (cd "logs/work-$t" && nice -n 19 "$bin" "$here/corpus/$t" $dict -timeout=10 \
        -rss_limit_mb=2048 -jobs=1 ${FUZZ_FLAGS:-} -max_total_time="$left" -print_final_stats=1 \
        -artifact_prefix="$here/artifacts/$t/" > /dev/null 2>&1)
    mv "logs/work-$t/fuzz-0.log" "logs/$t-$n.log"
    # A corpus input that timed out (on a loaded machine the timeout is wall-clock time) is
    # set aside in corpus-slow/, so that the next job does not stop on it again.
    for a in "artifacts/$t"/timeout-* "artifacts/$t"/slow-unit-*; do
        h=${a##*-}
        if [ -f "corpus/$t/$h" ]; then
            mkdir -p "corpus-slow/$t"
            mv "corpus/$t/$h" "corpus-slow/$t/"
        fi
    done
done
echo "$t: $(($(date +%s) - start)) s in $n jobs" >> logs/summary.txt
