#!/usr/bin/env bash
# An installation stands on its own: installs this build into a temporary prefix (nothing else is
# copied) and runs the default study with P/bin/wristlab and P/share/wristlab/configs from an
# unrelated folder while the source and build folders are out of reach (empty folders mounted
# over them in a private mount namespace). Its predictions.csv must equal the build tree's, and
# a config that names no reference data must find them in P/share/wristlab.
# Exit code 77 (a skip for ctest) when this system gives no private mount namespace.
# Usage: tests/install/relocated.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$(cd "$1" && pwd) source=$(cd "$2" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
config=configs/thesis-chapter3.toml

cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
mkdir "$work/elsewhere"
(cd "$work/elsewhere" && env -u WRISTLAB_DATA_DIR "$build/wristlab" run "$source/$config" \
  --out "$work/build-tree" --no-plots > /dev/null)

unshare_flags=(--mount)
[ "$(id -u)" -eq 0 ] || unshare_flags+=(--map-root-user)
if ! unshare "${unshare_flags[@]}" true 2> /dev/null; then
  echo "relocated: no private mount namespace here (unshare ${unshare_flags[*]}): not run"
  exit 77
fi
# A config that names no reference data: the installed binary takes them from P/share/wristlab.
printf 'study = "share-folder"\n[targets]\ncount = 4\nradius_deg = 15.0\n[hypotheses]\nrun = ["potential_energy"]\n' \
  > "$work/elsewhere/default-data.toml"
# The build folder first: it may lie inside the source folder.
env -u WRISTLAB_DATA_DIR unshare "${unshare_flags[@]}" sh -ec '
  mount -t tmpfs none "$1"
  mount -t tmpfs none "$2"
  test -z "$(ls -A "$2")"
  cd "$3"
  "$4/bin/wristlab" --version
  "$4/bin/wristlab" run "$4/share/wristlab/'"$config"'" --out "$3/out" --no-plots
  "$4/bin/wristlab" run default-data.toml --out "$3/default-data" --no-plots
  # The installed Python package, when there is one, finds the same share folder.
  if [ -d "$4/lib/python3/dist-packages/wristlab" ]; then
    PYTHONPATH="$4/lib/python3/dist-packages" /usr/bin/python3 -c "import sys, wristlab
wristlab.run_study(sys.argv[1], out=sys.argv[2])
wristlab.run_study(\"default-data.toml\", out=sys.argv[3])" \
      "$4/share/wristlab/'"$config"'" "$3/python-out" "$3/python-default-data"
  fi
' relocated "$build" "$source" "$work/elsewhere" "$work/prefix" > "$work/run.log" 2>&1 ||
  { cat "$work/run.log"; echo "relocated: the installed wristlab failed"; exit 1; }

if ! cmp "$work/build-tree/predictions.csv" "$work/elsewhere/out/predictions.csv"; then
  echo "relocated: predictions.csv differs from the build tree's"
  exit 1
fi
if [ -d "$work/prefix/lib/python3/dist-packages/wristlab" ] &&
  ! cmp "$work/build-tree/predictions.csv" "$work/elsewhere/python-out/predictions.csv"; then
  echo "relocated: the installed Python package's predictions.csv differs from the build tree's"
  exit 1
fi
echo "relocated: predictions.csv of the installed wristlab equals the build tree's ($(wc -l < "$work/elsewhere/out/predictions.csv") lines)"
