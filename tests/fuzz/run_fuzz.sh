#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan) and runs each for a bounded time over a seed
# corpus made of the shipped files, plus the crashes found so far (kept in regressions/).
# Usage: run_fuzz.sh SRC MAIN_BUILD [RUNS per parser target]   (exit 1 if a target crashes)
# Bounded by a fixed number of runs with a fixed seed (deterministic: what passes here passes in
# CI) and by a time cap; the sample target gets 20x the runs (it is much faster).
set -euo pipefail
SRC="$1"; MAIN_BUILD="$2"; RUNS="${3:-30000}"
BUILD="$MAIN_BUILD/fuzz"
command -v clang++ > /dev/null || { echo "clang++ missing: apt-get install clang libclang-rt-14-dev"; exit 1; }
cmake -S "$SRC/tests/fuzz" -B "$BUILD" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DCMAKE_BUILD_TYPE=Release > "$BUILD.configure.log" 2>&1 \
  || { cat "$BUILD.configure.log"; exit 1; }
cmake --build "$BUILD" -j "$(nproc)" > "$BUILD.build.log" 2>&1 || { tail -30 "$BUILD.build.log"; exit 1; }
work="$BUILD/corpus"; rm -rf "$work"; mkdir -p "$work"
# fuzz_one TARGET: its seed corpus, then its bounded run (log in $BUILD/fuzz_TARGET.log).
fuzz_one() {
  local t="$1" runs="$RUNS"
  mkdir -p "$work/$t"
  case $t in
    config) cp "$SRC/deploy/config/vehicle.yaml" "$work/$t/";;
    scenario) cp "$SRC"/deploy/scenarios/*.yaml "$work/$t/";;
    gains) "$MAIN_BUILD/components/design/aftc-design" --out "$work/$t/gains.yaml" > /dev/null 2>&1 || true;;
    sample) head -c 480 /dev/zero > "$work/$t/zeros";;
  esac
  [ -d "$SRC/tests/fuzz/regressions/$t" ] && cp "$SRC/tests/fuzz/regressions/$t"/* "$work/$t/" 2>/dev/null || true
  [ "$t" = sample ] && runs=$((RUNS * 20))
  ( cd "$BUILD" && ASAN_OPTIONS=detect_leaks=0 ./fuzz_$t -runs="$runs" -max_total_time=120 -max_len=4096 -timeout=10 \
      -rss_limit_mb=2048 -seed=1 -print_final_stats=1 "$work/$t" > "$BUILD/fuzz_$t.log" 2>&1 )
}
# Two targets at a time (the test runs alone, both cores are its own); each is single-threaded.
failed=0
for pair in "config scenario" "gains sample"; do
  pids=()
  for t in $pair; do fuzz_one "$t" & pids+=("$!:$t"); done
  for p in "${pids[@]}"; do
    t="${p#*:}"
    if wait "${p%%:*}"; then
      echo "== fuzz_$t: $(grep -E "^Done" "$BUILD/fuzz_$t.log" | tail -1)"
    else
      tail -40 "$BUILD/fuzz_$t.log"; echo "fuzz_$t found a crash (input saved in $BUILD)"; failed=1
    fi
  done
done
[ "$failed" -eq 0 ] || exit 1
echo "fuzzing: no crash"
