#!/usr/bin/env bash
# The multi-process test tier under load (a benchmark-style run: not a test, not for CI):
# `ctest -L multiprocess` (the label of tests/CMakeLists.txt; one test at a time) ROUNDS times in
# a row, default 10, with `stress-ng --cpu 1` loading one of the two cores beside each round. It
# stops at the first failing round, keeps that round's output, and reports how many rounds passed.
# Over the whole tier (no REGEX) it writes the section stress-multiprocess of bench/RESULTS.md
# (date, machine, rounds passed, the failing tests); with a REGEX (ctest -R) it only reports.
# Usage: bench/stress_multiprocess.sh [build-dir] [rounds=10] [REGEX]
#   A round of the whole tier takes many minutes: stress-ng runs for as long as the rounds do.
#   Exit 0 when every round passed, 1 when one failed, 2 on bad usage.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"; rounds="${2:-10}"; regex="${3:-}"
[[ "$rounds" =~ ^[1-9][0-9]*$ ]] || { echo "stress_multiprocess.sh: rounds '$rounds' is not a positive integer" >&2; exit 2; }
[ -f "$build/CTestTestfile.cmake" ] || { echo "stress_multiprocess.sh: '$build' is not a configured build directory" >&2; exit 2; }
command -v stress-ng > /dev/null || { echo "stress_multiprocess.sh: needs stress-ng (Debian package stress-ng)" >&2; exit 2; }
work="$build/bench/stress_multiprocess"; rm -rf "$work"; mkdir -p "$work"
stress_pid=""
stop_stress() {
  [ -n "$stress_pid" ] || return 0
  kill -TERM "$stress_pid" 2>/dev/null || true; wait "$stress_pid" 2>/dev/null || true; stress_pid=""
}
trap stop_stress EXIT INT TERM

filter=(-L multiprocess); [ -z "$regex" ] || filter+=(-R "$regex")
passed=0; failed=""; t_start=$SECONDS
for r in $(seq "$rounds"); do
  stress-ng --cpu 1 --quiet > "$work/stress-ng.log" 2>&1 &
  stress_pid=$!
  t0=$SECONDS; rc=0
  ctest --test-dir "$build" "${filter[@]}" -j1 --output-on-failure > "$work/round_$r.log" 2>&1 || rc=$?
  load="$(cut -d' ' -f1 /proc/loadavg)"
  stop_stress
  summary="$(grep -E '^[0-9]+% tests passed' "$work/round_$r.log" || echo "no ctest summary (exit $rc)")"
  skipped="$(grep -c -- '\*\*\*Skipped\|Not Run' "$work/round_$r.log" || true)"
  echo "round $r of $rounds: $summary, $skipped skipped, $((SECONDS - t0)) s, load $load at its end"
  if [ "$rc" -ne 0 ]; then
    failed="$(sed -n '/The following tests FAILED:/,$p' "$work/round_$r.log" | grep -E '^\s+[0-9]+ - ' | sed -E 's/^\s+[0-9]+ - //' | paste -sd';' -)"
    failed="${failed:-ctest exit $rc}"
    echo "round $r failed: $failed; its output: $work/round_$r.log"
    break
  fi
  passed=$r
done
result="$passed of $rounds rounds passed${failed:+ (round $((passed + 1)) failed: $failed)}"
echo "stress_multiprocess: $result, $((SECONDS - t_start)) s in total, stress-ng --cpu 1 beside every round"
if [ -z "$regex" ]; then
  tests="$(ctest --test-dir "$build" -N -L multiprocess | sed -nE 's/^Total Tests: ([0-9]+)$/\1/p')"
  {
    echo "## The multi-process test tier under load (bench/stress_multiprocess.sh)"
    echo
    echo "Run $(date -u +%Y-%m-%d) on: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(uname -sr)."
    echo "\`ctest -L multiprocess -j1\` ($tests tests) $rounds times in a row, \`stress-ng --cpu 1\` beside each round,"
    echo "stopping at the first failing round: $result, in $((SECONDS - t_start)) s."
  } | python3 "$here/bench/write_section.py" "$here/bench/RESULTS.md" stress-multiprocess bench/stress_multiprocess.sh
fi
[ -z "$failed" ] && [ "$passed" -eq "$rounds" ]
