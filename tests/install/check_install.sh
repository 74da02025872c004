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
