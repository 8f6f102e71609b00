#!/bin/sh
# Whole-process times of quatlab on the cyclotomic workloads W6–W9 and the large-field workload W10 (best of five).
#   sh benches/cyclo.sh [path/to/quatlab]
BIN=${1:-target/release/quatlab}
for f in benches/workloads/w6-rz1.proof benches/workloads/w7-mixed-40.proof \
         benches/workloads/w8-rz1-360.proof benches/workloads/w9-half-degree.proof \
         benches/workloads/w10-large-fields.proof; do
  best=""
  for i in 1 2 3 4 5; do
    s=$(date +%s.%N)
    "$BIN" check "$f" > /dev/null || { echo "$f: not verified"; exit 1; }
    e=$(date +%s.%N)
    t=$(echo "$e - $s" | bc)
    if [ -z "$best" ] || [ "$(echo "$t < $best" | bc)" = 1 ]; then best=$t; fi
  done
  echo "$f: best of 5: ${best} s"
done
