#!/usr/bin/env bash
# Whole-process timings of studies (wall seconds, median of N runs, --no-plots), and the
# parallel efficiency of 1 against 2 threads measured in the same run of this script.
# Usage: bench/run_studies.sh [BUILD_DIR] [N] [--monte-carlo]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
n=${2:-5}
cli="$build/wristlab"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

median_wall() {  # median wall time of "$@" over $n runs
  local times=()
  for _ in $(seq "$n"); do
    local t0 t1
    t0=$(date +%s.%N)
    "$@" > /dev/null 2>&1
    t1=$(date +%s.%N)
    times+=("$(awk "BEGIN {print $t1 - $t0}")")
  done
  printf '%s\n' "${times[@]}" | sort -g | awk '{a[NR]=$1} END {printf "%.3f", (NR%2) ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2}'
}

# The K_aa sweep of issue 5: 7 points x all 7 hypotheses x 72 targets.
cat > "$tmp/kaa7.toml" <<'TOML'
study = "kaa-sweep-all"
[hypotheses]
run = ["work", "effort", "postural_effort", "potential_energy", "path_length", "interaction", "coupled_interaction"]
[sweep]
K_aa_scale = [1, 1.5, 2, 2.5, 3, 4, 5]
TOML

echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "default study (7 x 72), 2 threads: $(median_wall "$cli" run configs/thesis-chapter3.toml --no-plots --out "$tmp/a") s"
t1=$(median_wall "$cli" run "$tmp/kaa7.toml" --no-plots --threads 1 --out "$tmp/b")
t2=$(median_wall "$cli" run "$tmp/kaa7.toml" --no-plots --threads 2 --out "$tmp/c")
echo "K_aa sweep (7 x 7 x 72), 1 thread: $t1 s, 2 threads: $t2 s, parallel efficiency $(awk "BEGIN {printf \"%.0f\", 100 * $t1 / (2 * $t2)}") %"
if [ "${3:-}" = "--monte-carlo" ]; then
  t0=$(date +%s.%N)
  "$cli" run configs/monte-carlo-subjects.toml --no-plots --out "$tmp/mc" > /dev/null 2>&1
  echo "Monte Carlo (1000 subjects x 2 x 72), 2 threads, one run: $(awk "BEGIN {printf \"%.1f\", $(date +%s.%N) - $t0}") s"
fi
