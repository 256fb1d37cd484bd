#!/usr/bin/env bash
# The test command of README's quick start: installs what is missing, builds, runs every test.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$here/build"
"$here/deploy/setup.sh" "$build"
cd "$build"
# The fuzz targets' clang build at the lowest priority beside the tests (it only takes idle
# cores); the fuzz test, which runs alone, waits for it. Its output: build/fuzz.build.log.
if command -v clang++ > /dev/null; then
  nice -n 19 bash "$here/tests/fuzz/run_fuzz.sh" "$here" "$build" --build-only > /dev/null 2>&1 &
fi
ctest --output-on-failure -j "$(nproc 2>/dev/null || echo 2)" --timeout 600 "$@"
