#!/usr/bin/env bash
# Whole-process timing of the variability study (configs/variability.toml: 7 hypotheses x 72
# targets x 50 open-loop noisy trials, --no-plots) on 1 and 2 threads: wall and CPU seconds of
# each run, and the parallel efficiency measured in the same run of this script; then the UCM
# analysis alone (build/ucm_bench). Usage: bench/variability.sh [BUILD_DIR] [TARGETS]
# (TARGETS: run the config with that many targets instead of 72).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
targets=${2:-72}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
sed "s/^count = 72$/count = $targets/" configs/variability.toml > "$tmp/variability.toml"
declare -A wall
for threads in 1 2; do
  /usr/bin/time -f "%e %U %S" -o "$tmp/time" "$build/wristlab" run "$tmp/variability.toml" --threads "$threads" \
    --no-plots --out "$tmp/out$threads" > /dev/null 2>&1
  read -r w u s < "$tmp/time"
  wall[$threads]=$w
  echo "variability.toml, $targets targets, $threads thread(s): wall $w s, CPU $(awk "BEGIN {print $u + $s}") s"
done
echo "parallel efficiency 1 -> 2 threads: $(awk "BEGIN {printf \"%.0f\", 100 * ${wall[1]} / (2 * ${wall[2]})}") %"
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
"$build/ucm_bench" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true 2>&1 | grep -E "median"
