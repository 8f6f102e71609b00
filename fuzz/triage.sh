#!/bin/sh
# Runs each artifact of a target once, without a timeout, and prints its CPU time (user +
# system seconds) and the last line the target printed. Usage: ./triage.sh check|exact [FILES]
# Run from the fuzz/ directory after `cargo fuzz build -s none -a TARGET`.
set -u
t=$1
shift
bin=target/x86_64-unknown-linux-gnu/release/$t
[ $# -eq 0 ] && set -- artifacts/$t/*
for f in "$@"; do
    /usr/bin/time -f "%U %S %M" -o /tmp/wt-d-triage.time "$bin" -rss_limit_mb=4096 -timeout=0 "$f" > /tmp/wt-d-triage.out 2>&1
    rc=$?
    read -r u s m < /tmp/wt-d-triage.time
    msg=$(grep -m1 -E "panicked|ERROR: libFuzzer" /tmp/wt-d-triage.out || echo ok)
    printf '%s\tcpu=%.2fs\trss=%sKB\trc=%s\t%s\n' "$(basename "$f")" "$(echo "$u + $s" | bc)" "$m" "$rc" "$msg"
done
