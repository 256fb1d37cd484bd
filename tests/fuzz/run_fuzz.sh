#!/usr/bin/env bash
# Builds the libFuzzer fuzzers with clang (ASan) and runs each for a fixed number of runs over a
# seed corpus made of the shipped files, plus the crashes found so far (kept in regressions/).
# Usage: run_fuzz.sh SRC MAIN_BUILD [RUNS per parser fuzzer]
# Exit 1 if a seed cannot be made, a fuzzer crashes, or a fuzzer stops before its runs are done
# (the time cap, out of memory, anything else). A fixed number of runs with a fixed seed (two
# runs can still take different paths: libFuzzer's own timing); the time cap only ends a run
# that hangs. The sample fuzzer gets 20x the runs (it is much faster), the gains fuzzer a third
# (each of its inputs is a whole gains file, ~27 KB). -max_len is the fuzzer's largest seed (at
# least 4096), so that no seed is cut.
set -euo pipefail
SRC="$1"; MAIN_BUILD="$2"; RUNS="${3:-30000}"
TIME_CAP_S=600
BUILD="$MAIN_BUILD/fuzz"
command -v clang++ > /dev/null || { echo "clang++ missing: apt-get install clang libclang-rt-14-dev"; exit 1; }
cmake -S "$SRC/tests/fuzz" -B "$BUILD" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DCMAKE_BUILD_TYPE=Release > "$BUILD.configure.log" 2>&1 \
  || { cat "$BUILD.configure.log"; exit 1; }
cmake --build "$BUILD" -j "$(nproc)" > "$BUILD.build.log" 2>&1 || { tail -30 "$BUILD.build.log"; exit 1; }
work="$BUILD/corpus"; rm -rf "$work"; mkdir -p "$work"

# seed NAME: its seed corpus in $work/NAME (fails naming what is missing).
seed() {
  local t="$1" dir="$work/$1"
  mkdir -p "$dir"
  case $t in
    config) cp "$SRC/deploy/config/vehicle.yaml" "$dir/";;
    scenario) cp "$SRC"/deploy/scenarios/*.yaml "$dir/";;
    gains)
      "$MAIN_BUILD/components/design/aftc-design" --out "$dir/gains.yaml" > "$BUILD/seed_gains.log" 2>&1 \
        || { cat "$BUILD/seed_gains.log"; echo "FAIL: the gains seed: aftc-design --out $dir/gains.yaml failed"; return 1; }
      [ -s "$dir/gains.yaml" ] || { echo "FAIL: the gains seed: aftc-design wrote no $dir/gains.yaml"; return 1; };;
    sample) head -c 480 /dev/zero > "$dir/zeros";;
  esac
  if [ -d "$SRC/tests/fuzz/regressions/$t" ]; then cp "$SRC/tests/fuzz/regressions/$t"/* "$dir/"; fi
  [ -n "$(ls -A "$dir")" ] || { echo "FAIL: no seed for fuzz_$t"; return 1; }
  ls "$dir" | wc -l > "$work/$t.seeds"  # the fuzzer adds its finds to $dir
}

# runs_of NAME: the runs fuzz_NAME must do; max_len_of NAME: its largest seed's size, at least 4096.
runs_of() {
  case $1 in
    sample) echo $((RUNS * 20));;
    gains) echo $((RUNS / 3));;
    *) echo "$RUNS";;
  esac
}
max_len_of() { { echo 4096; find "$work/$1" -type f -printf '%s\n'; } | sort -n | tail -1; }

# fuzz_one NAME: the bounded run of fuzz_NAME (log in $BUILD/fuzz_NAME.log).
fuzz_one() {
  local t="$1" max_len
  max_len="$(max_len_of "$t")"
  ( cd "$BUILD" && ASAN_OPTIONS=detect_leaks=0 ./fuzz_$t -runs="$(runs_of "$t")" -max_total_time=$TIME_CAP_S \
      -max_len="$max_len" -timeout=10 -rss_limit_mb=2048 -seed=1 -print_final_stats=1 "$work/$t" \
      > "$BUILD/fuzz_$t.log" 2>&1 )
}

# check_done NAME: fuzz_NAME did all its runs (libFuzzer's final stats), else says why not and fails.
check_done() {
  local t="$1" log="$BUILD/fuzz_$1.log" want done_runs secs
  want="$(runs_of "$t")"
  done_runs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)"
  secs="$(sed -n 's/^Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$log" | tail -1)"
  if [ -z "$done_runs" ]; then
    tail -20 "$log"; echo "FAIL: fuzz_$t: no final stats in its log"; return 1
  fi
  echo "== fuzz_$t: $done_runs of $want runs in ${secs:-?} s ($(cat "$work/$t.seeds") seeds, max_len $(max_len_of "$t"))"
  if [ "$done_runs" -lt "$want" ]; then
    tail -20 "$log"; echo "FAIL: fuzz_$t stopped after $done_runs of $want runs (its time cap is $TIME_CAP_S s; log $log)"; return 1
  fi
}

for t in config scenario gains sample; do seed "$t"; done
# Two lanes, one per core (the test runs alone; each fuzzer is single-threaded): the gains fuzzer,
# the slowest, in one; the three others one after another in the other.
lane() {
  local t bad=0
  for t in "$@"; do
    if fuzz_one "$t"; then
      check_done "$t" || bad=1
    else
      tail -40 "$BUILD/fuzz_$t.log"; echo "FAIL: fuzz_$t found a crash (input saved in $BUILD)"; bad=1
    fi
  done
  return "$bad"
}
failed=0
lane gains > "$BUILD/lane_gains.log" 2>&1 & gains_lane=$!
lane config scenario sample || failed=1
wait "$gains_lane" || failed=1
cat "$BUILD/lane_gains.log"
[ "$failed" -eq 0 ] || exit 1
echo "fuzzing: no crash, every fuzzer did all its runs"
