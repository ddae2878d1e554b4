#!/usr/bin/env bash
# A project of its own uses the installed CMake package: installs this build into a fresh
# prefix, builds tests/consumer against it (find_package(wristlab), wristlab::wristlab), runs it
# and compares its torque with the build's own `wristlab inverse-dynamics` for the same state.
# Usage: tests/install/consumer.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 source=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
run() { "$@" > "$work/log" 2>&1 || { cat "$work/log"; echo "consumer: failed: $*"; exit 1; }; }

run cmake --install "$build" --prefix "$work/prefix"
run cmake -S "$source/tests/consumer" -B "$work/consumer" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix"
run cmake --build "$work/consumer"
got=$("$work/consumer/consumer")

# The build's command line on the same state (male parameters): total_alpha, _beta, _gamma.
state="alpha,beta,gamma,alpha_dot,beta_dot,gamma_dot,alpha_ddot,beta_ddot,gamma_ddot
0.1,0.2,-0.1,1,2,3,4,5,6"
want=$(printf '%s\n' "$state" | "$build/wristlab" inverse-dynamics --params male |
  awk -F, 'NR == 2 { print $(NF-2), $(NF-1), $NF }')
hypotheses=$(find "$source/hypotheses" -name '*.cpp' ! -name builtin.cpp | wc -l)
expected="$want
hypotheses $hypotheses"
if [ "$got" != "$expected" ]; then
  printf 'consumer: the installed library gives\n%s\nthe build gives\n%s\n' "$got" "$expected"
  exit 1
fi
echo "consumer: $got"
