#!/bin/sh
# Before/after timing of `wristlab analyze-torques configs/chapter2-torques.toml --no-plots`
# in one run: the two builds alternate, so load from other work on the machine falls on both
# alike. Prints per-run wall, user and system seconds and the total / synthesis seconds that
# the command reports, then the medians. docs/benchmarks-torques.md records the results.
#
# Usage: bench/compare_torque_analysis.sh BEFORE_BUILD_DIR AFTER_BUILD_DIR [RUNS]
# (run from the source root; each build dir holds a `wristlab` binary).
set -eu
before=$1 after=$2 runs=${3:-5}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for i in $(seq "$runs"); do
  for which in before after; do
    eval dir=\$$which
    /usr/bin/time -f "%e %U %S" -o "$out/time" "$dir/wristlab" analyze-torques \
      configs/chapter2-torques.toml --no-plots --out "$out/$which" > "$out/msg"
    # "... in T s ..." (and, when reported, "(synthesis: S s of worker time)")
    total=$(sed -n 's/.* in \([0-9.e-]*\) s.*/\1/p' "$out/msg")
    synth=$(sed -n 's/.*synthesis: \([0-9.e-]*\) s.*/\1/p' "$out/msg")
    echo "$which $(cat "$out/time") ${total:-?} ${synth:--}" | tee -a "$out/all"
  done
done
cmp -s "$out/before/movements.csv" "$out/after/movements.csv" &&
  echo "movements.csv: identical" || echo "movements.csv: DIFFERS"
median() { sort -g | awk '{v[NR]=$1} END {print (NR%2) ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2}'; }
for which in before after; do
  w=$(awk -v k=$which '$1==k {print $2}' "$out/all" | median)
  u=$(awk -v k=$which '$1==k {print $3}' "$out/all" | median)
  s=$(awk -v k=$which '$1==k {print $4}' "$out/all" | median)
  echo "$which median: wall $w s, user $u s, sys $s s"
done
