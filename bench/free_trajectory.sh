#!/usr/bin/env bash
# Whole-run timing of configs/free-trajectory.toml (--no-plots): wall and CPU seconds, median of
# N runs, with the default worker processes and with none (2 threads in one process).
# Usage: bench/free_trajectory.sh [BUILD_DIR] [N]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
n=${2:-3}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
for processes in 0 1; do
  walls=()
  for i in $(seq "$n"); do
    /usr/bin/time -f "%e %U %S" -o "$tmp/t" "$build/wristlab" run configs/free-trajectory.toml --no-plots \
      --processes "$processes" --out "$tmp/r$processes-$i" > /dev/null 2>&1
    walls+=("$(cat "$tmp/t")")
  done
  printf '%s\n' "${walls[@]}" | sort -g | awk -v p="$processes" '{w[NR]=$1; c[NR]=$2+$3} END {m=int((NR+1)/2); printf "processes %s (0: automatic): median wall %.2f s, its CPU %.2f s\n", p, w[m], c[m]}'
done
cmp "$tmp/r0-1/predictions.csv" "$tmp/r1-1/predictions.csv" && echo "predictions identical with and without worker processes"
