#!/usr/bin/env bash
# Installs coop from the build tree into a temporary prefix, builds a downstream project with
# find_package(coop), and runs it on the paper's scenario.
set -euo pipefail
build=$1
source=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > /dev/null
cmake -S "$source/tests/install" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DEXAMPLE_SOURCE="$source/examples/run_paper.cpp" -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$work/build" > /dev/null
out=$("$work/build/run_paper" "$work/prefix/share/coop/scenarios/paper.yaml")
echo "$out"
grep -q "^joint_space .*h_r(T) = (-57\." <<< "$out"
# The installed Python package, when the bindings were built: importable from the prefix. A
# build with the bindings must install them; one without says that it skips the check.
pkg=$(find "$work/prefix" -name '_coop*.so' -print -quit)
if grep -q '^COOP_BUILD_PYTHON:BOOL=ON' "$build/CMakeCache.txt" && [ -z "$pkg" ]; then
  echo "check_install: the build has the Python bindings, but the install has no _coop module" >&2
  exit 1
fi
if [ -z "$pkg" ]; then
  echo "check_install: Python bindings not built (COOP_BUILD_PYTHON off): Python check skipped"
fi
if [ -n "$pkg" ]; then
  site=$(dirname "$(dirname "$pkg")")
  PYTHONPATH="$site" /usr/bin/python3 -c "
import coop
sc = coop.load_scenario('$work/prefix/share/coop/scenarios/paper.yaml')
assert sc.run_names == ['object_space', 'joint_space', 'object_space_task_spec'], sc.run_names
import coop.plot
print('python package', coop.__version__, 'from', coop.__file__)
"
fi
