#!/usr/bin/env bash
# The installed package (ctest package_downstream): `cmake --install` of the build tree BUILD into a fresh prefix;
# a downstream project built against it with find_package(wheelset CONFIG REQUIRED) runs an installed case whose
# profiles are measured ones from the installed data (WHEELSET_DATA_DIR points there, not at the source tree's), with
# the same result as the build tree's CLI; the installed CLI and Python package work. Usage: check.sh BUILD_DIR
set -euo pipefail
build=$1
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" > "$work/install.log"
export WHEELSET_DATA_DIR="$prefix/share/wheelset/data"
export WHEELSET_CACHE=off
cmake -S "$here" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" > "$work/configure.log"
cmake --build "$work/build" > "$work/build.log"
case="$prefix/share/wheelset/cases/examples/worn_heavy_haul.toml"  # wheel "na-worn": data/profiles
got=$("$work/build/downstream" "$case")
want=$("$build/apps/wheelset/wheelset" run "$case" --out "$work/run" --set simulation.end_time=0.5 --json |
       /usr/bin/python3 -c 'import json,sys; s=json.load(sys.stdin); print(s["termination"], "%.6f" % s["max_LV"]["left"])')
echo "downstream: $got; the build tree's CLI: $want"
[ "$got" = "$want" ]
if WHEELSET_DATA_DIR="$work/nothing" "$work/build/downstream" "$case" 2> "$work/err"; then
  echo "downstream ran without the data"; exit 1
fi
grep -q "nothing/profiles/wheel_NA_heavy_haul_worn.txt" "$work/err"  # the data really came from WHEELSET_DATA_DIR
"$prefix/bin/wheelset" --version
pydir=$(find "$prefix" -type d -name wheelset -path '*packages*' | head -1)
PYTHONPATH=$(dirname "$pydir") /usr/bin/python3 -c "
import wheelset, sys
assert wheelset.__file__.startswith('$prefix'), wheelset.__file__
r = wheelset.run('$case', {'simulation.end_time': 0.5})
print('installed python module:', r.termination, '%.6f' % r.summary['max_LV']['left'])
"
echo "package_downstream: ok"
