#!/usr/bin/env bash
# A fleet's vehicles kept apart: a content filter on vehicle_id, partitions per vehicle (aftc's way), or
# no filtering (each reader drops the other vehicles' samples). Runs aftc-bench-vehicle-filter's
# two processes (N vehicles' 1 kHz sensor streams out, one echoing reader per vehicle back) for
# each mode and fleet size, and writes the section "vehicle-filter" of bench/RESULTS.md: the CPU
# of both processes and the round trips. Not a test.
# Usage: bench/vehicle_filter.sh [build-dir] [seconds=10] [fleet sizes="1 8 16 32"]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"; seconds="${2:-10}"; sizes="${3:-1 8 16 32}"
bin="$build/bench/aftc-bench-vehicle-filter"
work="$build/bench/vehicle_filter"; rm -rf "$work"; mkdir -p "$work"
qos="$here/deploy/qos/aftc_qos.xml"
echo_pid=""
trap '[ -z "$echo_pid" ] || kill -TERM "$echo_pid" 2>/dev/null || true' EXIT INT TERM
round=0
for n in $sizes; do
  for mode in filter partition none; do
    round=$((round + 1))
    common=(--mode "$mode" --vehicles "$n" --qos "$qos" --domain 97 --topic-prefix "vf$$_$round")
    "$bin" echo "${common[@]}" > "$work/echo_${mode}_$n.json" 2> "$work/echo_${mode}_$n.log" &
    echo_pid=$!
    "$bin" drive "${common[@]}" --seconds "$seconds" > "$work/drive_${mode}_$n.json" 2> "$work/drive_${mode}_$n.log" \
      || echo "drive $mode $n failed: $(cat "$work/drive_${mode}_$n.log")" >&2
    kill -INT "$echo_pid"; wait "$echo_pid" || true; echo_pid=""
    echo "$(date +%T) $mode, $n vehicles: $(cat "$work/drive_${mode}_$n.json")"
  done
done
python3 "$here/bench/vehicle_filter_table.py" "$work" "$seconds" "$sizes" \
  | python3 "$here/bench/write_section.py" "$here/bench/RESULTS.md" vehicle-filter bench/vehicle_filter.sh
sed -n '/vehicle-filter:begin/,/vehicle-filter:end/p' "$here/bench/RESULTS.md"
